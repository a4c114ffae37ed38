//! `tablog web` over real HTTP: the page, the JSON API (answers, diagnostics with spans,
//! Stop, the limit on concurrent runs), the REPL sessions, and the default loopback binding.
//! The server runs as a child process on a free port (`--port 0`, the address is read from
//! its first line); requests go through a minimal HTTP/1.1 client over `TcpStream`.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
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

/// One request; the status and the body.
fn request(address: &str, method: &str, path: &str, body: Option<&Value>) -> (u16, String) {
    let mut stream = TcpStream::connect(address).expect("connect");
    stream
        .set_read_timeout(Some(Duration::from_secs(120)))
        .expect("timeout");
    let body = body.map(|b| b.to_string()).unwrap_or_default();
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        address,
        body.len()
    )
    .expect("send");
    let mut response = String::new();
    stream.read_to_string(&mut response).expect("read");
    let (head, body) = response.split_once("\r\n\r\n").expect("headers end");
    let status = head
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("status");
    (status, body.to_string())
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
