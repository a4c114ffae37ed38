//! `tablog web` over real HTTP: the page, the JSON API (answers, diagnostics with spans,
//! Stop, the limit on concurrent runs), the REPL sessions, and the default loopback binding.
//! The server runs as a child process on a free port (`--port 0`, the address is read from
//! its first line); requests go through a minimal HTTP/1.1 client over `TcpStream`.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

struct Server {
    child: Child,
    address: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(extra: &[&str]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tablog"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args(["web", "--port", "0"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("start tablog web");
    let mut line = String::new();
    BufReader::new(child.stdout.take().expect("stdout"))
        .read_line(&mut line)
        .expect("the server prints its address");
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("no address in {line:?}"));
    let address = url
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .to_string();
    Server { child, address }
}

/// One request; the status and the body. The body is read to its `Content-Length` (a
/// server may keep the connection open after it, as chromedriver does), or to the end.
fn request(address: &str, method: &str, path: &str, body: Option<&Value>) -> (u16, String) {
    let mut stream = TcpStream::connect(address).expect("connect");
    stream
        .set_read_timeout(Some(Duration::from_secs(120)))
        .expect("timeout");
    let body = body.map(|b| b.to_string()).unwrap_or_default();
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: {address}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .expect("send");
    let mut bytes = Vec::new();
    let mut buffer = [0u8; 8192];
    let header_end = loop {
        if let Some(i) = bytes.windows(4).position(|w| w == b"\r\n\r\n") {
            break i;
        }
        let n = stream.read(&mut buffer).expect("read");
        assert!(
            n > 0,
            "{method} {path}: the connection closed before the headers ended"
        );
        bytes.extend_from_slice(&buffer[..n]);
    };
    let head = String::from_utf8_lossy(&bytes[..header_end]).into_owned();
    let length = head.lines().find_map(|l| {
        let (name, value) = l.split_once(':')?;
        name.eq_ignore_ascii_case("content-length")
            .then(|| value.trim().parse::<usize>().ok())
            .flatten()
    });
    let mut content = bytes[header_end + 4..].to_vec();
    match length {
        Some(n) => {
            while content.len() < n {
                let got = stream.read(&mut buffer).expect("read");
                assert!(got > 0, "{method} {path}: the body was cut short");
                content.extend_from_slice(&buffer[..got]);
            }
            content.truncate(n);
        }
        None => {
            stream.read_to_end(&mut content).expect("read");
        }
    }
    let status = head
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("status");
    (status, String::from_utf8_lossy(&content).into_owned())
}

fn api(address: &str, path: &str, body: Value) -> (u16, Value) {
    let (status, text) = request(address, "POST", path, Some(&body));
    (
        status,
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}")),
    )
}

const SLOW: &str = "p :- between(1, 1000000000, X), X < 0. query(p).";

#[test]
fn page_api_and_repl() {
    let server = start(&["examples/alarm.pl"]);
    assert!(
        server.address.starts_with("127.0.0.1:"),
        "{}",
        server.address
    );
    let (status, page) = request(&server.address, "GET", "/", None);
    assert_eq!(status, 200);
    assert!(page.contains("tablog playground") && page.contains("/api/run"));
    let (_, examples) = request(&server.address, "GET", "/api/examples", None);
    let examples: Value = serde_json::from_str(&examples).expect("JSON");
    assert_eq!(examples["examples"][0]["name"], "examples/alarm.pl");

    let (status, r) = api(
        &server.address,
        "/api/run",
        json!({"program": "0.3::a. b :- a. query(b).", "task": "prob"}),
    );
    assert_eq!((status, &r["ok"]), (200, &json!(true)), "{r}");
    assert_eq!(r["result"]["results"][0]["query"], "b");
    let (_, r) = api(
        &server.address,
        "/api/run",
        json!({"program": "?::d. 0.6::w :- d. utility(w, 5). utility(d, -1).", "task": "dt"}),
    );
    assert_eq!(
        r["result"]["choices"][0],
        json!({"decision": "d", "value": 1}),
        "{r}"
    );

    let (_, r) = api(
        &server.address,
        "/api/run",
        json!({"program": "a.\nb :- c(.\n", "task": "prob"}),
    );
    assert_eq!(r["ok"], false);
    assert_eq!(r["diagnostics"][0]["span"]["line"], 2, "{r}");

    // A tab's REPL session keeps its clauses; another tab's does not see them.
    let (_, r) = api(
        &server.address,
        "/api/repl",
        json!({"session": "one", "input": "0.5::x."}),
    );
    assert_eq!(r["reply"], "% added x/0 (1 clause)\n");
    let (_, r) = api(
        &server.address,
        "/api/repl",
        json!({"session": "one", "input": "?- x."}),
    );
    assert_eq!(r["reply"], "x: 0.5\n");
    let (_, r) = api(
        &server.address,
        "/api/repl",
        json!({"session": "two", "input": "?- x."}),
    );
    assert_eq!(r["failed"], true, "{r}");
    // Stop reaches a REPL session's running input by the session id.
    let address = server.address.clone();
    let slow = std::thread::spawn(move || {
        let input = "?- between(1, 1000000000, X), X < 0.";
        api(
            &address,
            "/api/repl",
            json!({"session": "slow", "input": input}),
        )
    });
    std::thread::sleep(Duration::from_millis(700));
    let (_, r) = api(&server.address, "/api/stop", json!({"run": "slow"}));
    assert_eq!(r["stopped"], true, "{r}");
    let (_, r) = slow.join().expect("the slow input returns");
    assert!(r["reply"].as_str().unwrap().contains("interrupted"), "{r}");
    // A playground session writes no files.
    let target = std::env::temp_dir().join(format!("tablog-web-{}.svg", std::process::id()));
    let input = format!(":render {}", target.display());
    let (_, r) = api(
        &server.address,
        "/api/repl",
        json!({"session": "two", "input": input}),
    );
    assert_eq!(r["failed"], true, "{r}");
    assert!(!target.exists());
}

#[test]
fn stop_and_limits() {
    let server = start(&["--max-runs", "1", "--max-program", "1"]);
    let address = server.address.clone();
    let started = Instant::now();
    let slow = std::thread::spawn(move || {
        api(
            &address,
            "/api/run",
            json!({"run": "r1", "program": SLOW, "task": "prob"}),
        )
    });
    // While it runs, a second run is refused, then Stop ends the first.
    std::thread::sleep(Duration::from_millis(700));
    let (status, r) = api(
        &server.address,
        "/api/run",
        json!({"program": "a. query(a).", "task": "prob"}),
    );
    assert_eq!(status, 503, "{r}");
    let (_, r) = api(&server.address, "/api/stop", json!({"run": "r1"}));
    assert_eq!(r["stopped"], true);
    let (_, r) = slow.join().expect("the slow run returns");
    assert!(
        r["rendered"].as_str().unwrap().contains("interrupted"),
        "{r}"
    );
    assert!(started.elapsed() < Duration::from_secs(60));
    // Programs above --max-program KiB are refused.
    let big = "a. ".repeat(1000);
    let (_, r) = api(
        &server.address,
        "/api/run",
        json!({"program": big, "task": "prob"}),
    );
    assert!(
        r["rendered"].as_str().unwrap().contains("at most 1024"),
        "{r}"
    );
}

/// The decoded body of a chunked HTTP/1.1 response.
fn unchunked(body: &str) -> String {
    let mut out = String::new();
    let mut rest = body;
    while let Some((size, tail)) = rest.split_once("\r\n") {
        let n = usize::from_str_radix(size.trim(), 16).unwrap_or(0);
        if n == 0 || tail.len() < n {
            break;
        }
        out.push_str(&tail[..n]);
        rest = tail[n..].trim_start_matches("\r\n");
    }
    out
}

/// Standard base64 (the screenshots WebDriver returns).
fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let digits: Vec<u8> = text.bytes().filter_map(value).collect();
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let n =
            chunk.iter().fold(0u32, |acc, &d| (acc << 6) | u32::from(d)) << (6 * (4 - chunk.len()));
        let bytes = n.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    out
}

/// A WebDriver session on headless Chromium (chromedriver's W3C HTTP protocol).
struct Browser {
    driver: Child,
    address: String,
    session: String,
}

impl Drop for Browser {
    fn drop(&mut self) {
        // Chromium outlives a killed chromedriver, so the whole process group goes (the
        // driver leads its own); no request here, which could panic during a failing test's
        // unwinding.
        if let Ok(group) = i32::try_from(self.driver.id()) {
            // SAFETY: kill(2) with a negative pid signals that process group; no memory is
            // involved.
            unsafe {
                libc::kill(-group, libc::SIGKILL);
            }
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

impl Browser {
    /// Chromium under chromedriver, or `None` when they are not installed (CI installs them;
    /// under `CI=true` their absence fails the test).
    fn start() -> Option<Browser> {
        let (chromium, driver) = ("/usr/bin/chromium", "/usr/bin/chromedriver");
        if !std::path::Path::new(chromium).exists() || !std::path::Path::new(driver).exists() {
            assert!(
                std::env::var("CI").is_err(),
                "CI must install chromium and chromium-driver for the browser test"
            );
            eprintln!("skipped: no {chromium} or {driver}");
            return None;
        }
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .expect("a free port")
            .port();
        let driver = Command::new(driver)
            .process_group(0)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start chromedriver");
        let address = format!("127.0.0.1:{port}");
        let deadline = Instant::now() + Duration::from_secs(30);
        // Ready when it answers its status request.
        loop {
            if TcpStream::connect(&address).is_ok()
                && request(&address, "GET", "/status", None).0 == 200
            {
                break;
            }
            assert!(Instant::now() < deadline, "chromedriver did not start");
            std::thread::sleep(Duration::from_millis(100));
        }
        let profile = std::env::temp_dir().join(format!("tablog-chromium-{}", std::process::id()));
        let capabilities = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": chromium, "args": [
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--disable-quic", "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--window-size=1300,1000",
                format!("--user-data-dir={}", profile.display()),
            ]}
        }}});
        let mut browser = Browser {
            driver,
            address,
            session: String::new(),
        };
        let created = browser.call("POST", "/session", Some(capabilities));
        browser.session = created["sessionId"]
            .as_str()
            .unwrap_or_else(|| panic!("no session: {created}"))
            .to_string();
        Some(browser)
    }

    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let (_, text) = request(&self.address, method, path, body.as_ref());
        let text = if text.starts_with('{') {
            text
        } else {
            unchunked(&text)
        };
        let v: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
        v["value"].clone()
    }

    fn session_call(&self, method: &str, path: &str, body: Value) -> Value {
        self.call(
            method,
            &format!("/session/{}{path}", self.session),
            Some(body),
        )
    }

    fn open(&self, url: &str) {
        self.session_call("POST", "/url", json!({ "url": url }));
    }

    fn element(&self, css: &str) -> String {
        let found = self.session_call(
            "POST",
            "/element",
            json!({"using": "css selector", "value": css}),
        );
        found["element-6066-11e4-a52e-4f735466cecf"]
            .as_str()
            .unwrap_or_else(|| panic!("no element {css}: {found}"))
            .to_string()
    }

    fn click(&self, css: &str) {
        let e = self.element(css);
        self.session_call("POST", &format!("/element/{e}/click"), json!({}));
    }

    fn type_in(&self, css: &str, text: &str) {
        let e = self.element(css);
        self.session_call(
            "POST",
            &format!("/element/{e}/value"),
            json!({ "text": text }),
        );
    }

    /// The value of a JavaScript expression on the page.
    fn eval(&self, expression: &str) -> Value {
        self.session_call(
            "POST",
            "/execute/sync",
            json!({"script": format!("return {expression};"), "args": []}),
        )
    }

    /// Waits until the expression is true; panics with `what` after 30 s.
    fn wait(&self, expression: &str, what: &str) {
        let deadline = Instant::now() + Duration::from_secs(30);
        while self.eval(expression) != json!(true) {
            assert!(Instant::now() < deadline, "timed out waiting for {what}");
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Saves a screenshot of the page as `target/web-screenshots/NAME.png` (kept by CI).
    fn screenshot(&self, name: &str) {
        let png = self.session_call("GET", "/screenshot", json!({}));
        let bytes = base64_decode(png.as_str().expect("base64 PNG"));
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/web-screenshots");
        std::fs::create_dir_all(&dir).expect("screenshot folder");
        std::fs::write(dir.join(format!("{name}.png")), bytes).expect("write the screenshot");
    }

    /// Replaces the editor's program, as typing would (the page listens for `input`).
    fn set_program(&self, text: &str) {
        self.session_call(
            "POST",
            "/execute/sync",
            json!({"script": "const p = document.getElementById('program'); p.value = arguments[0]; p.dispatchEvent(new Event('input'));", "args": [text]}),
        );
    }
}

/// The page in a real browser: run a task and read the table, see a diagnostic underlined at
/// its span, act on the tabletop and step back, talk to the REPL pane, and Stop a run.
#[test]
fn the_page_in_a_real_browser() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let server = start(&[]);
    browser.open(&format!("http://{}/", server.address));
    browser.wait(
        "document.getElementById('example').options.length > 3",
        "the examples menu",
    );

    let paint = browser.eval(
        "performance.getEntriesByType('paint').map(e => e.startTime).reduce((a, b) => Math.min(a, b), 1e9)",
    );
    browser.set_program(include_str!("../../../examples/alarm.pl"));
    browser.click("button[data-task=prob]");
    browser.wait(
        "document.getElementById('results').innerText.includes('0.25381473')",
        "the probability table (ProbLog's alarm numbers)",
    );
    let run_ms = browser.eval("window.tablogLastRun");
    eprintln!("first paint {paint} ms; alarm.pl from Run to its table {run_ms} ms");
    assert_eq!(
        browser.eval("document.querySelector('#results td').innerText"),
        "alarm"
    );
    browser.screenshot("program_and_results");

    // Bounds (exact here: lower = upper), and sampling by a chosen method with intervals.
    browser.click("button[data-task=bounds]");
    browser.wait(
        "document.getElementById('results').innerText.includes('exact: the compilation finished')",
        "the bounds table",
    );
    assert_eq!(
        browser.eval("document.querySelector('#results th:nth-child(2)').innerText"),
        "lower"
    );
    browser.eval("document.getElementById('method').value = 'mh'");
    browser.click("button[data-task=sample]");
    browser.wait(
        "document.getElementById('results').innerText.includes('Metropolis-Hastings: 1000 samples')",
        "the chain's estimates",
    );
    let interval = browser.eval("document.querySelector('#results td:nth-child(3)').innerText");
    assert!(interval.as_str().unwrap().starts_with("± "), "{interval}");

    browser.set_program("a.\nb :- .\n");
    browser.click("button[data-task=prob]");
    browser.wait("document.querySelector('.diag') !== null", "the diagnostic");
    let diag = browser.eval("document.querySelector('.diag').innerText");
    assert!(
        diag.as_str().unwrap().starts_with("2:6 ParseError"),
        "{diag}"
    );
    let rendered = browser.eval("document.querySelector('#results pre.rendered').innerText");
    assert!(
        rendered.as_str().unwrap().contains("program.pl:2:6"),
        "{rendered}"
    );
    assert_eq!(
        browser.eval("document.querySelector('#highlight .err').innerText"),
        "."
    );

    // A tabletop action adds a frame, and a query run afterwards sees its effect.
    let scene = concat!(
        include_str!("../../../examples/scene.pl"),
        "query(tt_contact(o1, o2)).\n"
    );
    browser.set_program(scene);
    browser.wait("document.querySelector('#scene svg') !== null", "the scene");
    let frames = "document.querySelector('#scene svg').innerHTML.split('robot').length";
    let before = browser.eval(frames);
    browser.type_in("#action", "push(o1)\u{E007}");
    browser.wait(
        "document.getElementById('stepno').innerText === 'step 1 of 1'",
        "the step",
    );
    assert!(
        browser.eval(frames).as_u64() > before.as_u64(),
        "no frame was added"
    );
    browser.click("button[data-task=prob]");
    browser.wait(
        "document.getElementById('results').innerText.includes('tt_contact(o1,o2)')",
        "the query after the action",
    );
    assert_eq!(
        browser.eval("document.querySelectorAll('#results td')[1].innerText"),
        "1"
    );
    browser.screenshot("tabletop_timeline");
    browser.click("#back");
    browser.wait(
        "document.getElementById('stepno').innerText === 'step 0 of 1'",
        "a step back",
    );
    browser.click("button[data-task=prob]");
    browser.wait(
        "document.querySelectorAll('#results td')[1]?.innerText === '0'",
        "the query before the action",
    );

    browser.type_in("#repl-input", "0.5::x.\u{E007}");
    browser.wait(
        "document.getElementById('repl-log').innerText.includes('% added x/0')",
        "the REPL's reply",
    );
    browser.type_in("#repl-input", "?- x.\u{E007}");
    browser.wait(
        "document.getElementById('repl-log').innerText.includes('x: 0.5')",
        "the REPL's answer",
    );

    browser.set_program(SLOW);
    browser.click("button[data-task=prob]");
    browser.wait(
        "!document.getElementById('stop').disabled",
        "the Stop button",
    );
    browser.click("#stop");
    browser.wait(
        "document.getElementById('results').innerText.includes('interrupted')",
        "the interrupted run",
    );
}
