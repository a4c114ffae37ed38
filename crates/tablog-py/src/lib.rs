//! `tablog._native`: the Rust extension under the Python package `tablog`: Python calls →
//! [`tablog_core::Session`] runs → plain Python values (lists, tuples, numbers, strings).
//!
//! The Python side (`python/tablog`) wraps these in its `Term`, `Model` and error classes.
//! Terms cross the boundary in one compact encoding ([`convert`]): an atom is a `str`, a number
//! an `int` or `float`, a compound `(functor, (args...))`, a variable `("$VAR", name)` and a
//! double-quoted string `('"', text)`. Errors become the exception class of `tablog._errors`
//! that carries ProbLog's class name, with the message, the code, the rendered diagnostic
//! and the source location ([`convert::raise`]).
//!
//! Long calls release the GIL and run on a worker thread with a deep stack; the calling
//! thread polls for Ctrl-C and raises the run's interrupt flag ([`run::interruptible`]).

mod convert;
mod model;
mod run;
mod tabletop;

use pyo3::prelude::*;

/// The ProbLog text of an encoded term (`Term.__str__`): the one printer the CLI uses.
#[pyfunction]
fn term_text(term: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(convert::term_from_py(term)?.to_string())
}

/// An encoded term from its text (`Term.from_string`); a syntax error raises `ParseError`.
#[pyfunction]
fn parse_term<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let mut sources = tablog_core::source::SourceMap::default();
    let file = sources.add("<term>", text);
    match tablog_core::syntax::parse_term(file, text) {
        Ok(t) => convert::term_to_py(py, &convert::term_from_ast(&t)?),
        Err(diags) => Err(convert::raise(py, &sources, &diags)),
    }
}

/// The module `tablog._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(term_text, m)?)?;
    m.add_function(wrap_pyfunction!(parse_term, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
