//! Security headers on every response, and on HTML pages a Content-Security-Policy that
//! allows only the page's own inline scripts and styles, each by its SHA-256.
//!
//! The hashes come from the HTML as served (whatever `static/index.html` or the docs page
//! holds when the binary is built), computed the first time a page is served and kept:
//! editing a page cannot leave its policy stale.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, Method};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use base64::Engine;
use sha2::{Digest, Sha256};
use tower_http::cors::{AllowOrigin, CorsLayer};

use super::error::ApiError;

/// The largest HTML page whose body is read to compute its policy (ours are tens of KiB).
const MAX_HTML_BYTES: usize = 8 << 20;

/// Distinct pages whose policies are kept (the service serves two or three).
const MAX_CACHED_POLICIES: usize = 64;

/// What of a page's own code runs or applies: inline `<script>` and `<style>` contents,
/// `style="…"` and `on…="…"` attribute values, and whether it loads scripts or styles
/// from files.
#[derive(Debug, Default, PartialEq)]
pub struct InlineCode {
    pub scripts: Vec<String>,
    pub styles: Vec<String>,
    pub style_attributes: Vec<String>,
    pub handler_attributes: Vec<String>,
    pub external_scripts: bool,
    pub external_styles: bool,
}

fn find_ci(hay: &str, from: usize, needle: &str) -> Option<usize> {
    let h = hay.as_bytes();
    let n = needle.as_bytes();
    (from..h.len().saturating_sub(n.len() - 1)).find(|&i| h[i..i + n.len()].eq_ignore_ascii_case(n))
}

/// Attribute values as the HTML parser gives them to CSP: the common character references
/// decoded (a page with others would fail its own policy, which the browser test reports).
fn decode_attribute(v: &str) -> String {
    v.replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&apos;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

/// The attributes of a start tag beginning at `pos` (just after its name), and the index
/// after its `>`.
fn parse_attributes(html: &str, mut pos: usize) -> (Vec<(String, String)>, usize) {
    let b = html.as_bytes();
    let mut attrs = Vec::new();
    loop {
        while pos < b.len() && (b[pos].is_ascii_whitespace() || b[pos] == b'/') {
            pos += 1;
        }
        if pos >= b.len() {
            return (attrs, b.len());
        }
        if b[pos] == b'>' {
            return (attrs, pos + 1);
        }
        let start = pos;
        while pos < b.len()
            && !(b[pos].is_ascii_whitespace() || matches!(b[pos], b'=' | b'>' | b'/'))
        {
            pos += 1;
        }
        let name = html[start..pos].to_ascii_lowercase();
        while pos < b.len() && b[pos].is_ascii_whitespace() {
            pos += 1;
        }
        let mut value = String::new();
        if pos < b.len() && b[pos] == b'=' {
            pos += 1;
            while pos < b.len() && b[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if pos < b.len() && (b[pos] == b'"' || b[pos] == b'\'') {
                let quote = b[pos];
                let end = b[pos + 1..]
                    .iter()
                    .position(|&c| c == quote)
                    .map_or(b.len(), |e| pos + 1 + e);
                value = html[pos + 1..end].to_string();
                pos = (end + 1).min(b.len());
            } else {
                let start = pos;
                while pos < b.len() && !(b[pos].is_ascii_whitespace() || b[pos] == b'>') {
                    pos += 1;
                }
                value = html[start..pos].to_string();
            }
        }
        attrs.push((name, decode_attribute(&value)));
    }
}

/// Finds a page's inline code. A small scanner, not a full HTML parser: enough for pages
/// we write (comments, raw-text `<script>`/`<style>`, quoted or bare attributes).
pub fn inline_code(html: &str) -> InlineCode {
    // The HTML parser turns CR LF and CR into LF before anything is hashed.
    let html = html.replace("\r\n", "\n").replace('\r', "\n");
    let b = html.as_bytes();
    let mut out = InlineCode::default();
    let mut i = 0;
    while let Some(lt) = b[i..].iter().position(|&c| c == b'<').map(|p| i + p) {
        i = lt + 1;
        if html[i..].starts_with("!--") {
            i = html[i + 3..].find("-->").map_or(b.len(), |e| i + 3 + e + 3);
            continue;
        }
        if i >= b.len() || !b[i].is_ascii_alphabetic() {
            continue; // an end tag, a doctype or a stray '<'
        }
        let name_end = b[i..]
            .iter()
            .position(|&c| c.is_ascii_whitespace() || c == b'>' || c == b'/')
            .map_or(b.len(), |e| i + e);
        let name = html[i..name_end].to_ascii_lowercase();
        let (attrs, after) = parse_attributes(&html, name_end);
        let attr = |n: &str| attrs.iter().find(|(k, _)| k == n).map(|(_, v)| v.as_str());
        for (k, v) in &attrs {
            if k == "style" {
                out.style_attributes.push(v.clone());
            } else if k.starts_with("on") {
                out.handler_attributes.push(v.clone());
            }
        }
        i = after;
        match name.as_str() {
            "script" | "style" => {
                let close = find_ci(&html, after, &format!("</{name}")).unwrap_or(b.len());
                let content = html[after..close].to_string();
                if name == "style" {
                    out.styles.push(content);
                } else if attr("src").is_some() {
                    out.external_scripts = true;
                } else {
                    out.scripts.push(content);
                }
                i = close;
            }
            "link"
                if attr("rel").is_some_and(|r| r.to_ascii_lowercase().contains("stylesheet")) =>
            {
                out.external_styles = true;
            }
            _ => {}
        }
    }
    out
}

/// `'sha256-…'`, the CSP source of a piece of inline code.
pub fn hash_source(code: &str) -> String {
    let digest = Sha256::digest(code.as_bytes());
    format!(
        "'sha256-{}'",
        base64::engine::general_purpose::STANDARD.encode(digest)
    )
}

fn source_list(blocks: &[String], attributes: &[String], external: bool) -> String {
    let mut sources: Vec<String> = Vec::new();
    if external {
        sources.push("'self'".into());
    }
    if !attributes.is_empty() {
        // Lets the hashes match attribute values too (CSP Level 3); without it a style="…"
        // or onclick="…" could only be allowed by 'unsafe-inline'.
        sources.push("'unsafe-hashes'".into());
    }
    for code in blocks.iter().chain(attributes) {
        let h = hash_source(code);
        if !sources.contains(&h) {
            sources.push(h);
        }
    }
    if sources.is_empty() {
        "'none'".into()
    } else {
        sources.join(" ")
    }
}

/// The Content-Security-Policy of an HTML page: nothing but its own code (by hash), calls
/// to this origin, and no framing.
pub fn csp_for_html(html: &str) -> String {
    let code = inline_code(html);
    format!(
        "default-src 'none'; script-src {}; style-src {}; connect-src 'self'; \
         img-src 'self' data: blob:; font-src 'self'; base-uri 'none'; form-action 'self'; \
         frame-ancestors 'none'",
        source_list(
            &code.scripts,
            &code.handler_attributes,
            code.external_scripts
        ),
        source_list(&code.styles, &code.style_attributes, code.external_styles),
    )
}

/// Policies of the pages served so far, by the SHA-256 of the page.
#[derive(Default)]
pub(crate) struct PolicyCache {
    policies: Mutex<HashMap<[u8; 32], HeaderValue>>,
}

impl PolicyCache {
    fn policy(&self, html: &[u8]) -> HeaderValue {
        let key: [u8; 32] = Sha256::digest(html).into();
        let mut policies = self.policies.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(v) = policies.get(&key) {
            return v.clone();
        }
        let text = String::from_utf8_lossy(html);
        // Hashes are base64 and the rest ASCII: always a valid header value.
        let value = HeaderValue::from_str(&csp_for_html(&text))
            .unwrap_or_else(|_| HeaderValue::from_static("default-src 'none'"));
        if policies.len() < MAX_CACHED_POLICIES {
            policies.insert(key, value.clone());
        }
        value
    }
}

/// Adds `X-Content-Type-Options`, `Referrer-Policy` and `X-Frame-Options` to every
/// response, and the page's Content-Security-Policy to HTML responses.
pub(crate) async fn security_headers(
    State(cache): State<Arc<PolicyCache>>,
    req: Request,
    next: Next,
) -> Response {
    let mut res = next.run(req).await;
    let headers = res.headers_mut();
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    headers.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    headers.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    let is_html = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|ct| {
            ct.trim_start()
                .to_ascii_lowercase()
                .starts_with("text/html")
        });
    if !is_html {
        return res;
    }
    let (mut parts, body) = res.into_parts();
    let Ok(bytes) = axum::body::to_bytes(body, MAX_HTML_BYTES).await else {
        return ApiError::Internal("the page could not be read".into()).into_response();
    };
    parts
        .headers
        .insert(header::CONTENT_SECURITY_POLICY, cache.policy(&bytes));
    Response::from_parts(parts, Body::from(bytes))
}

/// Checks a CORS origin given by flag: `scheme://host[:port]`, as browsers send it in
/// `Origin` (no path, no trailing slash, no wildcard).
pub fn check_origin(origin: &str) -> Result<(), String> {
    let rest = origin
        .strip_prefix("https://")
        .or_else(|| origin.strip_prefix("http://"));
    let ok = rest.is_some_and(|host| {
        !host.is_empty()
            && host
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | ':' | '[' | ']'))
    });
    if ok {
        Ok(())
    } else {
        Err(format!(
            "CORS origin {origin:?}: expected scheme://host[:port], e.g. https://lab.example.org"
        ))
    }
}

/// The CORS layer for an allowlist of origins; `None` (CORS off: browsers refuse
/// cross-origin calls) when the list is empty. Origins not on the list get no
/// `Access-Control-Allow-Origin`, so their browsers refuse the response.
pub fn cors_layer(origins: &[String]) -> Option<CorsLayer> {
    let allowed: Vec<HeaderValue> = origins
        .iter()
        .filter(|o| check_origin(o).is_ok())
        .filter_map(|o| HeaderValue::from_str(o).ok())
        .collect();
    if allowed.is_empty() {
        return None;
    }
    Some(
        CorsLayer::new()
            .allow_origin(AllowOrigin::list(allowed))
            .allow_methods([Method::GET, Method::POST, Method::DELETE])
            .allow_headers([header::AUTHORIZATION, header::CONTENT_TYPE, header::ACCEPT])
            .expose_headers([
                header::RETRY_AFTER,
                header::LOCATION,
                header::WWW_AUTHENTICATE,
            ])
            .max_age(Duration::from_secs(600)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_inline_code_and_not_code_in_strings_or_comments() {
        let html = "<!doctype html><html><head><style>a{b:c}</style>\
            <!-- <script>not code</script> -->\
            <script>let s = \"<b style='x'>\";</script>\
            <script type=\"module\" src=\"/x.js\"></script></head>\
            <body><span style=\"--c:#1f77b4\" onclick='go(&quot;a&quot;)'>t</span>\
            <SCRIPT>y()</SCRIPT></body></html>";
        let code = inline_code(html);
        assert_eq!(code.styles, vec!["a{b:c}"]);
        assert_eq!(
            code.scripts,
            vec!["let s = \"<b style='x'>\";".to_string(), "y()".to_string()]
        );
        assert_eq!(code.style_attributes, vec!["--c:#1f77b4"]);
        assert_eq!(code.handler_attributes, vec!["go(\"a\")"]);
        assert!(code.external_scripts);
        assert!(!code.external_styles);
    }

    #[test]
    fn hash_source_is_the_csp_sha256_of_the_text() {
        // RFC 6234 test vector: SHA-256("abc") = ba7816bf 8f01cfea 414140de 5dae2223
        // b00361a3 96177a9c b410ff61 f20015ad, in base64 as below.
        assert_eq!(
            hash_source("abc"),
            "'sha256-ungWv48Bz+pBQUDeXa4iI7ADYaOWF3qctBD/YfIAFa0='"
        );
    }

    #[test]
    fn policy_without_inline_code_allows_none() {
        let csp = csp_for_html("<p>hello</p>");
        assert!(csp.contains("script-src 'none'"), "{csp}");
        assert!(csp.contains("style-src 'none'"), "{csp}");
        assert!(csp.contains("frame-ancestors 'none'"), "{csp}");
        assert!(!csp.contains("unsafe-inline"), "{csp}");
    }

    #[test]
    fn crlf_is_hashed_as_lf() {
        let code = inline_code("<script>a()\r\nb()\r</script>");
        assert_eq!(code.scripts, vec!["a()\nb()\n"]);
    }
}
