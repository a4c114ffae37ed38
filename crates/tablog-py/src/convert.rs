//! Values across the boundary: [`Term`] ⇄ the compact Python encoding (see the crate's
//! header), and diagnostics → the `tablog._errors` exception of their ProbLog class.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyString, PyTuple};
use tablog_core::diagnostics::{self, Diagnostic};
use tablog_core::source::SourceMap;
use tablog_core::syntax::ast;
use tablog_core::term::Literal;
use tablog_core::Term;

/// The functor of the pair that encodes a variable.
const VAR: &str = "$VAR";
/// The functor of the pair that encodes a double-quoted string.
const STR: &str = "\"";

/// Deeper terms are refused instead of overflowing the stack of either side.
const MAX_DEPTH: usize = 10_000;

/// A term in the Python encoding.
pub fn term_to_py<'py>(py: Python<'py>, term: &Term) -> PyResult<Bound<'py, PyAny>> {
    term_to_py_at(py, term, 0)
}

fn term_to_py_at<'py>(py: Python<'py>, term: &Term, depth: usize) -> PyResult<Bound<'py, PyAny>> {
    if depth > MAX_DEPTH {
        return Err(PyValueError::new_err("term too deep to convert"));
    }
    Ok(match term {
        Term::Atom(name) => PyString::new(py, name).into_any(),
        Term::Int(i) => i.into_pyobject(py)?.into_any(),
        Term::Float(x) => PyFloat::new(py, *x).into_any(),
        Term::Str(text) => PyTuple::new(py, [STR, text.as_str()])?.into_any(),
        Term::Var(name) => PyTuple::new(py, [VAR, name.as_str()])?.into_any(),
        Term::Compound(functor, args) => {
            let args: Vec<Bound<'py, PyAny>> = args
                .iter()
                .map(|a| term_to_py_at(py, a, depth + 1))
                .collect::<PyResult<_>>()?;
            let args = PyTuple::new(py, args)?;
            PyTuple::new(py, [PyString::new(py, functor).into_any(), args.into_any()])?.into_any()
        }
    })
}

/// A term from the Python encoding.
pub fn term_from_py(value: &Bound<'_, PyAny>) -> PyResult<Term> {
    term_from_py_at(value, 0)
}

fn term_from_py_at(value: &Bound<'_, PyAny>, depth: usize) -> PyResult<Term> {
    if depth > MAX_DEPTH {
        return Err(PyValueError::new_err("term too deep to convert"));
    }
    if let Ok(name) = value.cast::<PyString>() {
        return Ok(Term::Atom(name.to_cow()?.into_owned()));
    }
    if value.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err("a bool is not a term"));
    }
    if value.is_instance_of::<PyInt>() {
        return match value.extract::<i64>() {
            Ok(i) => Ok(Term::Int(i)),
            Err(_) => Err(PyValueError::new_err(
                "integer out of range: tablog's integers are 64-bit",
            )),
        };
    }
    if let Ok(x) = value.cast::<PyFloat>() {
        return Ok(Term::Float(x.value()));
    }
    if let Ok(pair) = value.cast::<PyTuple>() {
        if pair.len() == 2 {
            let head: String = pair.get_item(0)?.extract()?;
            let tail = pair.get_item(1)?;
            if let Ok(args) = tail.cast::<PyTuple>() {
                if args.is_empty() {
                    return Ok(Term::Atom(head));
                }
                let args = args
                    .iter()
                    .map(|a| term_from_py_at(&a, depth + 1))
                    .collect::<PyResult<_>>()?;
                return Ok(Term::Compound(head, args));
            }
            let text: String = tail.extract()?;
            match head.as_str() {
                VAR => return Ok(Term::Var(text)),
                STR => return Ok(Term::Str(text)),
                _ => {}
            }
        }
    }
    Err(PyTypeError::new_err(format!(
        "not an encoded term: {}",
        value.repr()?
    )))
}

/// A parsed term as a value (variables keep their names).
pub fn term_from_ast(t: &ast::Term) -> PyResult<Term> {
    term_from_ast_at(t, 0)
}

fn term_from_ast_at(t: &ast::Term, depth: usize) -> PyResult<Term> {
    if depth > MAX_DEPTH {
        return Err(PyValueError::new_err("term too deep to convert"));
    }
    Ok(match &t.kind {
        ast::TermKind::Var(v) => Term::Var(v.clone()),
        ast::TermKind::Atom(a) => Term::Atom(a.clone()),
        ast::TermKind::Int(i) => Term::Int(*i),
        ast::TermKind::Float(x) => Term::Float(*x),
        ast::TermKind::Str(s) => Term::Str(s.clone()),
        ast::TermKind::Compound(f, args) => Term::Compound(
            f.clone(),
            args.iter()
                .map(|a| term_from_ast_at(a, depth + 1))
                .collect::<PyResult<_>>()?,
        ),
    })
}

/// A list of literals as `[(term, value)]`.
pub fn literals_to_py<'py>(py: Python<'py>, literals: &[Literal]) -> PyResult<Bound<'py, PyAny>> {
    let items: Vec<Bound<'py, PyAny>> = literals
        .iter()
        .map(|l| {
            let t = term_to_py(py, &l.term)?;
            Ok(PyTuple::new(py, [t, l.value.into_pyobject(py)?.to_owned().into_any()])?.into_any())
        })
        .collect::<PyResult<_>>()?;
    Ok(pyo3::types::PyList::new(py, items)?.into_any())
}

/// The exception for a run's diagnostics: the class of `tablog._errors` named after the first
/// diagnostic's ProbLog class, built with its message, its code, every diagnostic rendered
/// as the CLI shows it, and the location `(file, line, column)` of its span (or `None`).
pub fn raise(py: Python<'_>, sources: &SourceMap, diags: &[Diagnostic]) -> PyErr {
    let Some(first) = diags.first() else {
        return PyValueError::new_err("the run failed without a diagnostic");
    };
    let rendered = diagnostics::render(diags, sources, false);
    let location = first.span.and_then(|s| {
        let file = sources.try_get(s.file)?;
        let before = file.text.get(..s.start as usize)?;
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Some((file.name.clone(), line, column))
    });
    let build = || -> PyResult<PyErr> {
        let errors = py.import("tablog._errors")?;
        let class = errors
            .getattr("error_class")?
            .call1((first.class.name(),))?;
        let exc = class.call1((
            first.message.clone(),
            first.code,
            rendered.clone(),
            location.clone(),
        ))?;
        Ok(PyErr::from_value(exc))
    };
    build().unwrap_or_else(|e| e)
}
