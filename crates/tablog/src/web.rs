//! `tablog web`: a local playground. HTTP requests → the page (embedded), runs of the JSON API
//! ([`api::run`]), REPL inputs of per-tab sessions, Stop.
//!
//! Routes: `GET /` the page; `GET /api/examples` the example programs (the FILEs given, then
//! the shipped `examples/`); `POST /api/run` one task (see [`api`]); `POST /api/stop
//! {"run": ID}` raises that run's interrupt flag; `POST /api/repl {"session": ID, "input":
//! TEXT}` one REPL input in that tab's session (the REPL's commands and transactions).
//!
//! Limits: every run has the server's budgets (`--timeout`, `--max-memory`), at most
//! `--max-runs` run at once (others get 503), programs above `--max-program` KiB are refused,
//! files the programs read are confined to the served folder, and the server listens on
//! 127.0.0.1 unless `--host` says otherwise.

pub mod api;

use axum::extract::State;
use axum::http::{header, StatusCode};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde_json::{json, Value};
use std::collections::HashMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The page: editor, tasks, results, tabletop, REPL (no external resources).
const PAGE: &str = include_str!("web/page.html");

/// The shipped examples, embedded so the menu works wherever the binary runs.
const EXAMPLES: &[(&str, &str)] = &[
    ("alarm.pl", include_str!("../../../examples/alarm.pl")),
    ("graph.pl", include_str!("../../../examples/graph.pl")),
    (
        "placement_dt.pl",
        include_str!("../../../examples/placement_dt.pl"),
    ),
    (
        "affordance.pl",
        include_str!("../../../examples/affordance.pl"),
    ),
    ("scene.pl", include_str!("../../../examples/scene.pl")),
];

/// REPL sessions kept at once (the least recently used goes first).
const MAX_SESSIONS: usize = 32;

/// `tablog web`'s settings.
#[derive(Clone, Debug)]
pub struct WebOptions {
    pub files: Vec<PathBuf>,
    pub host: String,
    pub port: u16,
    pub open: bool,
    pub limits: api::RunLimits,
    pub max_runs: usize,
}

struct Server {
    limits: api::RunLimits,
    /// The served folder: programs read files only inside it.
    dir: PathBuf,
    examples: Vec<(String, String)>,
    runs: Arc<tokio::sync::Semaphore>,
    /// The interrupt flag of each running run, by the id its request gave.
    running: Mutex<HashMap<String, Arc<AtomicBool>>>,
    sessions: Mutex<HashMap<String, (crate::repl::Repl, Instant)>>,
}

/// Serves until the process is stopped; prints the address first.
pub fn serve(options: WebOptions) -> ExitCode {
    let dir = options
        .files
        .first()
        .and_then(|f| f.parent().map(PathBuf::from))
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or_else(|| PathBuf::from("."));
    let dir = dir.canonicalize().unwrap_or(dir);
    crate::configure_files(tablog_core::loader::FileSystem {
        sandbox: Some(dir.clone()),
        ..Default::default()
    });
    let mut examples = Vec::new();
    for f in &options.files {
        match std::fs::read_to_string(f) {
            Ok(text) => examples.push((f.display().to_string(), text)),
            Err(e) => {
                eprintln!("IOError: cannot read {}: {e}", f.display());
                return ExitCode::from(1);
            }
        }
    }
    examples.extend(
        EXAMPLES
            .iter()
            .map(|(n, t)| (format!("examples/{n}"), t.to_string())),
    );
    let server = Arc::new(Server {
        limits: options.limits.clone(),
        dir,
        examples,
        runs: Arc::new(tokio::sync::Semaphore::new(options.max_runs.max(1))),
        running: Mutex::default(),
        sessions: Mutex::default(),
    });
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        // Grounding and compiling recurse deeply: the blocking threads get the CLI's stack.
        .thread_stack_size(1 << 30)
        .max_blocking_threads(options.max_runs.max(1) + 4)
        .build()
    {
        Ok(r) => r,
        Err(e) => {
            eprintln!("cannot start the server: {e}");
            return ExitCode::from(1);
        }
    };
    runtime.block_on(async move {
        let address = format!("{}:{}", options.host, options.port);
        let listener = match tokio::net::TcpListener::bind(&address).await {
            Ok(l) => l,
            Err(e) => {
                eprintln!("cannot listen on {address}: {e}");
                return ExitCode::from(1);
            }
        };
        let url = match listener.local_addr() {
            Ok(a) => format!("http://{a}/"),
            Err(_) => format!("http://{address}/"),
        };
        println!("tablog web: serving {url} (Ctrl-C stops)");
        if options.open {
            let _ = std::process::Command::new("xdg-open").arg(&url).spawn();
        }
        let app = Router::new()
            .route("/", get(|| async { Html(PAGE) }))
            .route("/api/examples", get(examples_list))
            .route("/api/run", post(run))
            .route("/api/stop", post(stop))
            .route("/api/repl", post(repl))
            .with_state(server);
        match axum::serve(listener, app).await {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("the server stopped: {e}");
                ExitCode::from(1)
            }
        }
    })
}

async fn examples_list(State(server): State<Arc<Server>>) -> Json<Value> {
    let list: Vec<Value> = server
        .examples
        .iter()
        .map(|(name, text)| json!({"name": name, "program": text}))
        .collect();
    Json(json!({ "examples": list }))
}

/// A JSON reply with a status.
fn reply(status: StatusCode, body: Value) -> Response {
    (status, [(header::CACHE_CONTROL, "no-store")], Json(body)).into_response()
}

async fn run(State(server): State<Arc<Server>>, Json(request): Json<Value>) -> Response {
    let permit = match run_permit(&server) {
        Ok(p) => p,
        Err(busy) => return busy,
    };
    let id = request["run"].as_str().unwrap_or("").to_string();
    let flag = Arc::new(AtomicBool::new(false));
    if !id.is_empty() {
        lock(&server.running).insert(id.clone(), flag.clone());
    }
    let worker = server.clone();
    let result = tokio::task::spawn_blocking(move || {
        let out = api::run(&request, &worker.limits, &worker.dir, flag);
        drop(permit);
        out
    })
    .await;
    lock(&server.running).remove(&id);
    match result {
        Ok(body) => reply(StatusCode::OK, body),
        Err(_) => reply(
            StatusCode::INTERNAL_SERVER_ERROR,
            api::usage("internal error in tablog (a bug: please report the program)"),
        ),
    }
}

async fn stop(State(server): State<Arc<Server>>, Json(request): Json<Value>) -> Response {
    let id = request["run"].as_str().unwrap_or("");
    // A run by its id, or a REPL session's running input by the session id.
    let found = lock(&server.running).get(id).cloned();
    if let Some(flag) = &found {
        flag.store(true, Ordering::SeqCst);
    }
    reply(StatusCode::OK, json!({ "stopped": found.is_some() }))
}

async fn repl(State(server): State<Arc<Server>>, Json(request): Json<Value>) -> Response {
    let id = request["session"].as_str().unwrap_or("").to_string();
    let input = request["input"].as_str().unwrap_or("").to_string();
    if id.is_empty() {
        return reply(
            StatusCode::BAD_REQUEST,
            api::usage("a REPL input needs its session id"),
        );
    }
    if input.len() > server.limits.max_program_bytes {
        return reply(
            StatusCode::PAYLOAD_TOO_LARGE,
            api::usage("the input is too long"),
        );
    }
    let permit = match run_permit(&server) {
        Ok(p) => p,
        Err(busy) => return busy,
    };
    // The session is taken out while its input runs (a second input of the same tab
    // meanwhile gets a fresh session), and put back after; its interrupt flag is listed
    // under the session id, so `/api/stop` reaches the running input.
    let mut repl = lock(&server.sessions)
        .remove(&id)
        .map(|(r, _)| r)
        .unwrap_or_else(|| {
            let mut r = crate::repl::Repl::new();
            r.writes_files = false;
            r.interrupt = Some(Arc::new(AtomicBool::new(false)));
            r.options = tablog_core::session::RunOptions::budgeted(
                Instant::now(),
                server.limits.timeout,
                server.limits.max_memory,
            );
            r
        });
    if let Some(flag) = &repl.interrupt {
        lock(&server.running).insert(id.clone(), flag.clone());
    }
    let worker = server.clone();
    let session_id = id.clone();
    let result = tokio::task::spawn_blocking(move || {
        repl.failed.set(false);
        let text = repl.handle(&input);
        let failed = repl.failed.get();
        let quit = std::mem::take(&mut repl.quit);
        let mut sessions = lock(&worker.sessions);
        if sessions.len() >= MAX_SESSIONS {
            if let Some(oldest) = sessions
                .iter()
                .min_by_key(|(_, (_, used))| *used)
                .map(|(k, _)| k.clone())
            {
                sessions.remove(&oldest);
            }
        }
        if !quit {
            sessions.insert(id, (repl, Instant::now()));
        }
        drop(permit);
        json!({"reply": text, "failed": failed, "ended": quit})
    })
    .await;
    lock(&server.running).remove(&session_id);
    match result {
        Ok(body) => reply(StatusCode::OK, body),
        Err(_) => reply(
            StatusCode::INTERNAL_SERVER_ERROR,
            api::usage("internal error in tablog (a bug: please report the input)"),
        ),
    }
}

/// A place among the `--max-runs` concurrent runs, or the 503 reply that there is none.
fn run_permit(server: &Server) -> Result<tokio::sync::OwnedSemaphorePermit, Response> {
    server.runs.clone().try_acquire_owned().map_err(|_| {
        reply(
            StatusCode::SERVICE_UNAVAILABLE,
            api::usage("the server is busy with other runs; try again when one finishes"),
        )
    })
}

/// The lock, also after a panic elsewhere (the maps stay usable).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}
