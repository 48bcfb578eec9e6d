// Browser test of the dashboard in headless Chromium, driven over the DevTools protocol
// with Node's built-in WebSocket (no npm packages, nothing downloaded).
//
//   node --experimental-websocket tests/browser/dashboard.js http://127.0.0.1:PORT SHOT.png
//
// Loads the page, runs a small sweep, checks that points are drawn as NDJSON lines arrive,
// cancels it, checks that the stream ended as cancelled and that the server stopped
// computing (its work counter stops growing), runs a simulation, shows a field error, and
// saves a screenshot; then drives every other panel — the stiffness kinds (constant, Fourier,
// gear geometry), the exact solver, cell mapping with its attractor table, the mesh-stiffness
// panel and its figure, the API key (sent as a Bearer header, kept in sessionStorage) and the
// link to the API docs — checking after every run that the page is no wider than its
// viewport, and saves a screenshot of each (SHOT's name with the panel's appended).
// Exits non-zero on any failure.
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");

const [base, shot] = process.argv.slice(2);
if (!base || !shot) {
  console.error("usage: dashboard.js BASE_URL SCREENSHOT.png");
  process.exit(2);
}
const port = 9300 + Math.floor(Math.random() * 500);
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "geardyn-chromium-"));
const chromium = process.env.CHROMIUM || "chromium";
const browser = spawn(
  chromium,
  [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    `--user-data-dir=${profile}`, `--remote-debugging-port=${port}`, "--window-size=1400,1800",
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
  const setValue = (id, value) =>
    evaluate(`(() => { const e = document.getElementById(${JSON.stringify(id)}); e.value = ${JSON.stringify(value)}; e.dispatchEvent(new Event('input', {bubbles: true})); e.dispatchEvent(new Event('change', {bubbles: true})); return true; })()`);
  const click = (id) => evaluate(`(document.getElementById(${JSON.stringify(id)}).click(), true)`);
  const state = () => evaluate(`document.getElementById('status').dataset.state`);
  const drawn = () => evaluate(`Number(document.getElementById('bifurcation').dataset.pointsDrawn || 0)`);
  const computed = async () => (await (await fetch(`${base}/healthz`)).json());

  await send("Page.enable");
  await send("Emulation.setDeviceMetricsOverride", { width: 1400, height: 1800, deviceScaleFactor: 1, mobile: false });
  await send("Page.navigate", { url: `${base}/` });
  await waitFor(`document.readyState === 'complete' && !!document.getElementById('run-sweep')`, 10000, "the page");
  check((await evaluate(`document.getElementById('omega').value`)) === "0.7", "the form holds the paper preset");

  // A sweep long enough to cancel in the middle: 400 points of 200 periods each.
  await setValue("parameter", "omega");
  await setValue("start", "0.7");
  await setValue("stop", "1.7");
  await setValue("points", "400");
  await setValue("transient", "150");
  await setValue("record", "50");
  await setValue("max-period", "16");
  await click("run-sweep");
  await waitFor(`Number(document.getElementById('bifurcation').dataset.pointsDrawn || 0) >= 5`, 30000, "sweep points to be drawn");
  const before = await drawn();
  check(before >= 5 && (await state()) === "running", `points appear while the sweep runs (${before} drawn)`);
  check(Number(await evaluate(`parseFloat(document.getElementById('progress').value ?? document.getElementById('progress').dataset.value ?? 0)`)) >= 0, "a progress bar");
  await click("cancel-sweep");
  await waitFor(`document.getElementById('status').dataset.state === 'cancelled'`, 5000, "the cancelled state");
  check((await state()) === "cancelled", "cancel ends the stream");
  const after = await drawn();
  check(after < 400, `the stream stopped early (${after} of 400 points)`);
  // The server stops computing: its counter of finished trajectories stops growing.
  await sleep(1500);
  const c1 = await computed();
  await sleep(1500);
  const c2 = await computed();
  check(JSON.stringify(c1.work) === JSON.stringify(c2.work), `the server stopped computing (${JSON.stringify(c1.work)} then ${JSON.stringify(c2.work)})`);

  // A short simulation draws its phase portrait.
  await setValue("transient", "100");
  await setValue("record", "16");
  await setValue("max-period", "8");
  await click("run-simulation");
  await waitFor(`document.getElementById('status').dataset.state === 'done'`, 20000, "the simulation");
  check(Number(await evaluate(`Number(document.getElementById('phase-portrait').dataset.pointsDrawn || 0)`)) > 0, "the phase portrait is drawn");

  // A bad value gets the API's message beside its field.
  await setValue("contact-ratio", "2.5");
  await click("run-simulation");
  await waitFor(`document.getElementById('status').dataset.state === 'error'`, 10000, "the error state");
  const fieldError = await evaluate(`(() => { const e = document.querySelector('.field-error[data-error-for="model.stiffness.contact_ratio"]'); return e ? e.textContent : ''; })()`);
  check(/between 1 and 2/.test(fieldError), `the error is shown beside contact_ratio ("${fieldError}")`);
  await setValue("contact-ratio", "1.68");

  // A small impact map is drawn cell by cell.
  await setValue("nx", "8");
  await setValue("ny", "6");
  await click("run-impact-map");
  await waitFor(`Number(document.getElementById('impact-map').dataset.cellsDrawn || 0) > 0`, 60000, "the impact map");
  check(Number(await evaluate(`Number(document.getElementById('impact-map').dataset.cellsDrawn || 0)`)) === 48, "the impact map draws its 8 × 6 cells");

  const screenshot = async (file) => {
    const s = await send("Page.captureScreenshot", { format: "png", captureBeyondViewport: true });
    fs.writeFileSync(file, Buffer.from(s.result.data, "base64"));
    check(fs.statSync(file).size > 10000, `screenshot saved to ${file}`);
  };
  const fitsViewport = async (after) => {
    // The viewport's width is the layout viewport's, without the vertical scroll bar.
    const [sw, vw] = await evaluate(`[document.documentElement.scrollWidth, document.documentElement.clientWidth]`);
    check(sw === vw, `after ${after} the page's scroll width ${sw} equals the viewport width ${vw}`);
  };
  const panelShot = (name) => screenshot(shot.replace(/\.png$/, "") + "-" + name + ".png");
  const runAndWait = async (button, what, ms) => {
    await evaluate(`(document.getElementById('status').dataset.state = 'idle', true)`);
    await click(button);
    await waitFor(`['done', 'error'].includes(document.getElementById('status').dataset.state)`, ms, what);
    const st = await state();
    check(st === "done", `${what} succeeds (${st}: ${await evaluate("document.getElementById('status').textContent")})`);
    await fitsViewport(what);
  };
  await fitsViewport("the direct impact map");
  await screenshot(shot);

  // The API key: kept in sessionStorage, sent as a Bearer header, never in the URL.
  await setValue("api-key", "test-key-123");
  await evaluate(`(() => { window.__seen = []; const f = window.fetch; window.fetch = (u, i) => { window.__seen.push([String(u), (i && i.headers && i.headers.Authorization) || ""]); return f(u, i); }; return true; })()`);
  await runAndWait("run-simulation", "a simulation with an API key", 20000);
  const seen = await evaluate(`window.__seen`);
  check(seen.length > 0 && seen.every(([u, a]) => a === "Bearer test-key-123" && !u.includes("test-key")), `every request carries the key as a Bearer header (${JSON.stringify(seen)})`);
  check((await evaluate(`sessionStorage.getItem('geardyn.api-key')`)) === "test-key-123", "the key is kept in sessionStorage");
  await setValue("api-key", "");

  // The link to the API docs leads to the bundled Swagger UI.
  const docs = await evaluate(`(async () => { const a = document.getElementById('api-docs'); const r = await fetch(a.href); return [a.getAttribute('href'), r.status, (await r.text()).includes('swagger-ui')]; })()`);
  check(docs[0] === "/docs/" && docs[1] === 200 && docs[2], `the API docs link works (${JSON.stringify(docs)})`);

  // Every stiffness kind and the exact solver.
  await setValue("stiffness-kind", "constant");
  check(await evaluate(`document.getElementById('contact-ratio').closest('.row').hidden && !document.getElementById('stiff-k0').closest('.row').hidden`), "constant stiffness shows k0 only");
  await runAndWait("run-simulation", "a simulation with constant stiffness", 20000);
  await setValue("stiffness-kind", "fourier");
  await runAndWait("run-simulation", "a simulation with Fourier stiffness", 20000);
  await setValue("stiffness-kind", "gear_geometry");
  await runAndWait("run-simulation", "a simulation with gear-geometry stiffness", 30000);
  await setValue("stiffness-kind", "rectangular");
  await setValue("method", "exact");
  await runAndWait("run-simulation", "a simulation with the exact solver", 20000);
  await setValue("method", "dopri5");
  await panelShot("simulation");

  // Cell mapping: the attractors as a table, one row each.
  await setValue("map-method", "cell-mapping");
  await setValue("nx", "20");
  await setValue("ny", "15");
  await setValue("transient", "100");
  await setValue("record", "16");
  await runAndWait("run-impact-map", "a cell-mapping impact map", 60000);
  const rows = await evaluate(`document.querySelectorAll('#attractors tbody tr').length`);
  check(rows > 0 && !(await evaluate(`document.getElementById('attractors-wrap').hidden`)), `the attractors are a table (${rows} rows)`);
  await panelShot("cell-mapping");

  // Mesh stiffness: the summary, the figure, and its fit pasted into the model.
  await runAndWait("run-mesh-stiffness", "the mesh stiffness", 30000);
  await waitFor(`document.getElementById('mesh-stiffness-img').complete && document.getElementById('mesh-stiffness-img').naturalWidth > 0`, 10000, "the mesh-stiffness figure");
  const summary = await evaluate(`document.getElementById('mesh-stiffness-summary').textContent`);
  check(/contact ratio/.test(summary) && !/\d\.\d{9,}/.test(summary), `the summary is formatted (${summary})`);
  await click("use-rectangular-fit");
  check((await evaluate(`document.getElementById('stiffness-kind').value`)) === "rectangular", "the rectangular fit is in the model");
  await panelShot("mesh-stiffness");

  // A sweep of another parameter, downwards, to the end; and the SVG figure to download.
  await setValue("parameter", "zeta");
  await setValue("start", "0.01");
  await setValue("stop", "0.1");
  await setValue("points", "6");
  await setValue("direction", "down");
  await setValue("transient", "50");
  await setValue("record", "16");
  await runAndWait("run-sweep", "a ζ sweep", 60000);
  await runAndWait("sweep-svg", "the sweep's SVG figure", 60000);
  check(/^blob:/.test(await evaluate(`document.getElementById('svg-link').href`)) && (await evaluate(`document.getElementById('svg-link').download`)).endsWith(".svg"), "the figure can be downloaded as SVG");
  await panelShot("sweep");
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
    console.log(passed ? "browser test passed" : `browser test: ${failures} failed`);
    process.exit(passed ? 0 : 1);
  });
