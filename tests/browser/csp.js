// The dashboard under its Content-Security-Policy, in headless Chromium over the DevTools
// protocol (Node's built-in WebSocket; nothing downloaded).
//
//   node --experimental-websocket tests/browser/csp.js http://127.0.0.1:PORT
//
// Every `securitypolicyviolation` event of the page is recorded from before its first
// byte is parsed. The page must load, run a simulation and draw it, then a physical pair's
// simulation and speed sweep (tables, the frequency-response figure), with no violation;
// then an injected inline script (not in the policy) must be refused and reported, which
// shows that the policy is enforced and that a violation would be seen. Exits non-zero
// on any failure.
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");

const [base] = process.argv.slice(2);
if (!base) {
  console.error("usage: csp.js BASE_URL");
  process.exit(2);
}
const port = 9800 + Math.floor(Math.random() * 500);
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "geardyn-csp-"));
const chromium = process.env.CHROMIUM || "chromium";
const browser = spawn(
  chromium,
  [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    `--user-data-dir=${profile}`, `--remote-debugging-port=${port}`, "--window-size=1200,1200",
    "about:blank",
  ],
  { stdio: ["ignore", "ignore", "pipe"] },
);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok" : "FAILED"} - ${what}`);
  if (!ok) failures += 1;
}

// Runs in the page before its own code; DevTools-injected code is not subject to the CSP.
const RECORD_VIOLATIONS = `
  window.__cspViolations = [];
  document.addEventListener("securitypolicyviolation", (e) => {
    window.__cspViolations.push({
      directive: e.effectiveDirective || e.violatedDirective,
      blocked: e.blockedURI,
      sample: e.sample,
      line: e.lineNumber,
    });
  });
`;

async function main() {
  let page;
  for (let i = 0; i < 200 && !page; i++) {
    try {
      const targets = await (await fetch(`http://127.0.0.1:${port}/json`)).json();
      page = targets.find((t) => t.type === "page");
    } catch (_) {}
    if (!page) await sleep(100);
  }
  if (!page) throw new Error("chromium did not start");
  const ws = new WebSocket(page.webSocketDebuggerUrl);
  await new Promise((r, e) => { ws.onopen = r; ws.onerror = e; });
  let id = 0;
  const pending = new Map();
  ws.onmessage = (m) => {
    const d = JSON.parse(m.data);
    if (d.id && pending.has(d.id)) { pending.get(d.id)(d); pending.delete(d.id); }
  };
  const send = (method, params = {}) =>
    new Promise((r) => { const i = ++id; pending.set(i, r); ws.send(JSON.stringify({ id: i, method, params })); });
  const evaluate = async (expression) => {
    const r = await send("Runtime.evaluate", { expression, returnByValue: true, awaitPromise: true });
    if (r.result.exceptionDetails) throw new Error(`${expression}: ${JSON.stringify(r.result.exceptionDetails)}`);
    return r.result.result.value;
  };
  const waitFor = async (expression, ms, what) => {
    const until = Date.now() + ms;
    while (Date.now() < until) {
      if (await evaluate(expression)) return true;
      await sleep(50);
    }
    check(false, `timed out waiting for ${what}`);
    return false;
  };
  const violations = () => evaluate(`JSON.stringify(window.__cspViolations || null)`);

  const policy = (await fetch(`${base}/`)).headers.get("content-security-policy") || "";
  check(/script-src 'sha256-/.test(policy) && !/unsafe-inline/.test(policy), `the page has a hash-only policy (${policy.slice(0, 60)}…)`);

  await send("Page.enable");
  await send("Page.addScriptToEvaluateOnNewDocument", { source: RECORD_VIOLATIONS });
  await send("Page.navigate", { url: `${base}/` });
  await waitFor(`document.readyState === 'complete' && !!document.getElementById('run-simulation')`, 10000, "the page");
  await sleep(300);
  check((await violations()) === "[]", `the page loads with no CSP violation (${await violations()})`);

  // The page's own (hashed) script runs: a simulation is posted and drawn.
  const set = (id, v) => evaluate(`(() => { const e = document.getElementById(${JSON.stringify(id)}); e.value = ${JSON.stringify(v)}; e.dispatchEvent(new Event('input', {bubbles: true})); e.dispatchEvent(new Event('change', {bubbles: true})); return true; })()`);
  await set("transient", "100");
  await set("record", "16");
  await set("max-period", "8");
  await evaluate(`(document.getElementById('run-simulation').click(), true)`);
  await waitFor(`document.getElementById('status').dataset.state === 'done'`, 20000, "the simulation");
  check(Number(await evaluate(`Number(document.getElementById('phase-portrait').dataset.pointsDrawn || 0)`)) > 0, "the simulation is drawn under the policy");
  check((await violations()) === "[]", `no CSP violation while it runs (${await violations()})`);

  // A physical gear pair: its tables, and a speed sweep whose frequency-response figure is
  // shown from a blob: URL, all under the policy.
  await set("model-kind", "physical");
  await evaluate(`(document.getElementById('status').dataset.state = 'idle', document.getElementById('run-simulation').click(), true)`);
  await waitFor(`document.getElementById('status').dataset.state === 'done'`, 30000, "the physical simulation");
  check((await evaluate(`document.querySelectorAll('#physical-outputs tbody tr').length`)) > 10, "the physical outputs are listed under the policy");
  await set("parameter", "speed_rpm");
  await set("start", "2000");
  await set("stop", "6000");
  await set("points", "3");
  await evaluate(`(document.getElementById('status').dataset.state = 'idle', document.getElementById('run-sweep').click(), true)`);
  await waitFor(`document.getElementById('status').dataset.state === 'done'`, 30000, "the speed sweep");
  check((await evaluate(`document.getElementById('frequency-response-img').naturalWidth`)) > 0, "the frequency-response figure is shown under the policy");
  check((await violations()) === "[]", `no CSP violation with a physical pair (${await violations()})`);

  // A control: inline code that is not the page's own is refused, and reported.
  await evaluate(`(() => { const s = document.createElement('script'); s.textContent = 'window.__injected = true;'; document.body.appendChild(s); return true; })()`);
  await sleep(300);
  check((await evaluate(`window.__injected === true`)) === false, "an injected inline script does not run");
  const seen = JSON.parse(await violations());
  check(seen.length === 1 && /^script-src/.test(seen[0].directive), `and its violation is reported (${JSON.stringify(seen)})`);
  ws.close();
}

main()
  .catch((e) => { console.error(e); failures += 1; })
  .finally(async () => {
    const exited = new Promise((r) => browser.once("exit", r));
    browser.kill();
    await Promise.race([exited, sleep(3000)]);
    try {
      fs.rmSync(profile, { recursive: true, force: true });
    } catch (_) {
      // Chromium may still be writing its profile; it lives in the temporary directory.
    }
    const passed = failures === 0;
    console.log(passed ? "CSP browser test passed" : `CSP browser test: ${failures} failed`);
    process.exit(passed ? 0 : 1);
  });
