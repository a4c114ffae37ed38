//! `'$db_rows'(Db, Table, Row)`: the rows of a database table (library(db), `sqlite_load/1,2`)
//! that match `Row`'s bound arguments, looked up in the database when called (an indexed
//! `WHERE` on the bound columns), never copied into the program.
//!
//! Values read as ProbLog reads them: integers and floats as numbers, text as an atom that
//! carries its quotes (`'ann'`) and unifies with the plain atom (`ann`), as `csv_load/2`'s
//! cells do; SQL `NULL` is the atom `null`.

use super::Builtin;
use crate::diagnostics::ErrorClass;
use crate::ground::engine::{Cont, Engine, Res};
use crate::ground::heap::TermRef;
use crate::ir::term::Cell;
use crate::loader::DbValue;

pub const TABLE: &[(&str, u32, Builtin)] = &[("$db_rows", 3, db_rows)];

fn db_rows(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let (Cell::Int(index), Cell::Atom(table)) = (
        e.heap.cell(e.heap.deref(args)),
        e.heap.cell(e.heap.deref(args + 1)),
    ) else {
        return Err(e.error(
            ErrorClass::CallModeError,
            "tablog::db::rows",
            "'$db_rows'/3 is internal to sqlite_load/1,2".into(),
        ));
    };
    let Some(db) = e.prog.databases.get(index as usize).cloned() else {
        return Err(e.error(
            ErrorClass::CallModeError,
            "tablog::db::rows",
            format!("no database {index} was loaded"),
        ));
    };
    let table = e.name(table).to_string();
    let row = e.heap.deref(args + 2);
    let arity = match e.heap.cell(row) {
        Cell::Functor(_, n) => n,
        _ => 0,
    };
    let mut bound = Vec::new();
    for i in 0..arity {
        let a = e.heap.deref(row + 1 + i);
        let value = match e.heap.cell(a) {
            Cell::Int(v) => DbValue::Int(v),
            Cell::Float(v) => DbValue::Float(v),
            // A quote-carrying atom (a cell read before) asks for its plain text.
            Cell::Atom(s) | Cell::Str(s) => {
                let plain = e.heap.aliases.get(&s).copied().unwrap_or(s);
                DbValue::Text(e.name(plain).to_string())
            }
            // A compound matches no cell.
            Cell::Functor(..) => return Ok(()),
            _ => continue,
        };
        bound.push((i as usize, value));
    }
    let rows = db
        .rows(&table, &bound)
        .map_err(|msg| e.error(ErrorClass::IoError, "tablog::db::lookup", msg))?;
    for values in rows {
        let m = e.heap.mark();
        let mut ok = values.len() == arity as usize;
        for (i, value) in values.iter().enumerate() {
            if !ok {
                break;
            }
            let cell = value_cell(e, value);
            let t = e.heap.push(cell);
            ok = e.heap.unify(row + 1 + i as u32, t);
        }
        let r = if ok { k(e) } else { Ok(()) };
        e.heap.undo(m);
        r?;
    }
    Ok(())
}

fn value_cell(e: &mut Engine, value: &DbValue) -> Cell {
    match value {
        DbValue::Int(v) => Cell::Int(*v),
        DbValue::Float(v) => Cell::Float(*v),
        DbValue::Null => Cell::Atom(e.interner.intern("null")),
        DbValue::Text(text) => {
            let quoted = e.interner.intern(&format!("'{text}'"));
            let plain = e.interner.intern(text);
            e.heap.aliases.insert(quoted, plain);
            Cell::Atom(quoted)
        }
    }
}
