//! The compiler's portfolio: ground program + variable orders → the first circuit any order
//! finishes, by probing small budgets, a two-thread race, or (reproducible) turns.
//!
//! Entry points for [`super::compile`]: [`probe`] and [`in_turn`] try the orders one after
//! another on one thread; [`race`] runs them at once and takes the first to finish.

use super::bdd::{Exhausted, Limits};
use super::{
    budget_error, compile_with, detached, member_order, Circuit, CompileError, CompileOptions,
    Order,
};
use crate::diagnostics::Diagnostic;
use crate::ground::ground_program::GroundProgram;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// How long the first portfolio member runs alone before the second one starts.
pub(super) const HEAD_START: std::time::Duration = std::time::Duration::from_millis(30);

/// Stack of a compiling thread: the compiler recurses as deep as the BDD.
const STACK_BYTES: usize = 256 << 20;

/// Node budget of the probing round (see [`probe`]), and the first of the reproducible turns.
const PROBE_NODES: usize = 1 << 16;

/// Small programs need no race: each order in turn gets a small node budget
/// ([`PROBE_NODES`]: 64k nodes) on one thread, and the first to finish wins. This
/// wastes at most a few milliseconds on the orders that run out, where a race would put two
/// threads on cores that others may be using (docs/benchmarks.md, "Design measurements").
/// `None`: every probe ran out of nodes, and the portfolio takes over.
pub(super) fn probe<'c>(
    gp: &GroundProgram,
    orders: &[Order],
    options: &CompileOptions,
    limits: &'c Limits,
) -> Option<Result<Circuit<'c>, CompileError>> {
    rounds(
        gp,
        orders,
        options,
        limits,
        &[PROBE_NODES.min(options.max_nodes)],
    )
}

/// The reproducible portfolio: no race, but each order in turn on one thread with a node
/// budget growing fourfold from 64k to `max_nodes`; the first to finish wins. Which order wins
/// depends only on node counts, so the circuit (and every float computed on it) is the same on
/// every run and machine, and a program that one order compiles in a few hundred thousand nodes
/// no longer waits for the other to exhaust the whole budget. The work lost on orders that run
/// out is a geometric series: at most about 3 times the winner's. When the last round runs
/// out too, that budget error is the answer.
pub(super) fn in_turn<'c>(
    gp: &GroundProgram,
    orders: &[Order],
    options: &CompileOptions,
    limits: &'c Limits,
) -> Result<Circuit<'c>, CompileError> {
    let mut budgets = vec![PROBE_NODES.min(options.max_nodes)];
    while let Some(&last) = budgets.last().filter(|&&b| b < options.max_nodes) {
        budgets.push(last.saturating_mul(4).min(options.max_nodes));
    }
    rounds(gp, orders, options, limits, &budgets)
        .unwrap_or(Err(CompileError::Budget(Exhausted::Nodes)))
}

/// One thread (with the compiler's deep stack) tries every order under each node budget in
/// turn; the first compilation that does not run out of nodes is the answer (`None`: all did).
fn rounds<'c>(
    gp: &GroundProgram,
    orders: &[Order],
    options: &CompileOptions,
    limits: &'c Limits,
    budgets: &[usize],
) -> Option<Result<Circuit<'c>, CompileError>> {
    let run = || {
        // Each member's variable order is computed on its first round only.
        let mut variable_orders: Vec<Option<Vec<_>>> = vec![None; orders.len()];
        for &budget in budgets {
            for (&order, cached) in orders.iter().zip(variable_orders.iter_mut()) {
                let round = CompileOptions {
                    max_nodes: budget,
                    ..options.clone()
                };
                let variable_order = cached.get_or_insert_with(|| member_order(gp, order));
                match compile_with(gp, order, variable_order, &round, limits) {
                    Err(CompileError::Budget(Exhausted::Nodes)) => continue,
                    other => return Some(other),
                }
            }
        }
        None
    };
    std::thread::scope(|scope| {
        match std::thread::Builder::new()
            .stack_size(STACK_BYTES)
            .spawn_scoped(scope, run)
        {
            Ok(handle) => handle.join().unwrap_or(None),
            Err(_) => run(),
        }
    })
}

/// The two-thread race of [`super::compile`] once every probe has run out: the first member
/// alone for [`HEAD_START`], then the second; the first to finish cancels the other.
pub(super) fn race(
    gp: &GroundProgram,
    orders: &[Order],
    options: &CompileOptions,
    limits: &Limits,
    started: Instant,
) -> Result<Circuit<'static>, Vec<Diagnostic>> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::scope(|scope| {
        let spawn = |order: Order| {
            let (worker_tx, inline_tx) = (tx.clone(), tx.clone());
            let spawned = std::thread::Builder::new()
                .stack_size(STACK_BYTES)
                .spawn_scoped(scope, move || {
                    let variable_order = member_order(gp, order);
                    let _ =
                        worker_tx.send(compile_with(gp, order, &variable_order, options, limits));
                });
            if spawned.is_err() {
                // No thread to be had: compile this order here instead.
                let variable_order = member_order(gp, order);
                let _ = inline_tx.send(compile_with(gp, order, &variable_order, options, limits));
            }
        };
        let mut pending = orders.iter().copied();
        let mut running = 0;
        // The budget that stopped a member; an interrupt outranks time outranks memory outranks
        // nodes in the message.
        let mut reason = Exhausted::Cancelled;
        loop {
            if running == 0 {
                match pending.next() {
                    Some(order) => {
                        spawn(order);
                        running += 1;
                    }
                    None => break,
                }
            }
            let result = if pending.len() > 0 {
                match rx.recv_timeout(HEAD_START) {
                    Ok(r) => r,
                    Err(_) => {
                        spawn(pending.next().expect("a member is pending"));
                        running += 1;
                        continue;
                    }
                }
            } else {
                rx.recv().expect("a running member holds a sender")
            };
            running -= 1;
            match result {
                Ok(c) => {
                    limits.cancel.store(true, Ordering::Relaxed);
                    return Ok(detached(c));
                }
                Err(CompileError::Fatal(d)) => {
                    limits.cancel.store(true, Ordering::Relaxed);
                    return Err(d);
                }
                Err(CompileError::Budget(r)) => {
                    let rank = |r: Exhausted| {
                        [
                            Exhausted::Cancelled,
                            Exhausted::Nodes,
                            Exhausted::Memory,
                            Exhausted::Time,
                            Exhausted::Interrupted,
                        ]
                        .iter()
                        .position(|&x| x == r)
                    };
                    if rank(r) > rank(reason) {
                        reason = r;
                    }
                    if matches!(r, Exhausted::Time | Exhausted::Interrupted) {
                        // Out of time or interrupted: the other members are too.
                        pending.by_ref().for_each(drop);
                    }
                }
            }
        }
        Err(budget_error(
            gp,
            options,
            reason,
            limits.peak_nodes.load(Ordering::Relaxed),
            started,
        ))
    })
}
