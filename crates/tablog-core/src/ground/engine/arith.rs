//! Arithmetic evaluation for `is/2` and the comparisons, with ProbLog 2.3's function set and
//! its Python-based semantics (`/` is float division, `//` and `mod` floor, `round` rounds half
//! to even, integer `**` stays integral for non-negative exponents).

use super::{Engine, Halt};
use crate::diagnostics::ErrorClass;
use crate::ground::heap::TermRef;
use crate::ir::term::Cell;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Num {
    Int(i64),
    Float(f64),
}

impl Num {
    pub fn as_f64(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(x) => x,
        }
    }

    pub fn cell(self) -> Cell {
        match self {
            Num::Int(i) => Cell::Int(i),
            Num::Float(x) => Cell::Float(x),
        }
    }
}

fn err(e: &Engine, message: String) -> Halt {
    e.error(
        ErrorClass::ArithmeticError,
        "tablog::ground::arithmetic",
        message,
    )
}

fn int_of(e: &Engine, x: Num, op: &str) -> Result<i64, Halt> {
    match x {
        Num::Int(i) => Ok(i),
        Num::Float(f) => Err(err(e, format!("`{op}` needs integer arguments, got {f}"))),
    }
}

fn overflow(e: &Engine, op: &str) -> Halt {
    err(e, format!("integer overflow in `{op}`"))
}

fn float_to_int(e: &Engine, x: f64) -> Result<Num, Halt> {
    if x.is_finite() && x.abs() < 9.2e18 {
        Ok(Num::Int(x as i64))
    } else {
        Err(err(e, format!("cannot convert {x} to an integer")))
    }
}

/// Evaluates the arithmetic operand `t` of the builtin `op` (`is`, `<`, ...): an operand with
/// an unbound variable is ProbLog's `CallModeError`, naming the builtin and the expression.
pub fn eval_operand(e: &Engine, t: TermRef, op: &str) -> Result<Num, Halt> {
    if !e.heap.is_ground(t) {
        let (span, label) = e.blame();
        return Err(Halt::Error(Box::new(
            crate::diagnostics::Diagnostic::new(
                ErrorClass::CallModeError,
                "tablog::ground::instantiation",
                format!(
                    "instantiation error in `{op}/2`: the expression `{}` has an unbound variable",
                    e.show(t)
                ),
            )
            .at(span, label)
            .help(format!(
                "`{op}/2` evaluates ground arithmetic: bind every variable of its expression before the call"
            )),
        )));
    }
    eval(e, t)
}

/// Evaluates an arithmetic expression on the heap.
pub fn eval(e: &Engine, t: TermRef) -> Result<Num, Halt> {
    let d = e.heap.deref(t);
    match e.heap.cell(d) {
        Cell::Int(i) => Ok(Num::Int(i)),
        Cell::Float(x) => Ok(Num::Float(x)),
        Cell::Ref(_) => Err(e.error(
            ErrorClass::CallModeError,
            "tablog::ground::instantiation",
            "instantiation error: an arithmetic expression contains an unbound variable".into(),
        )),
        Cell::Atom(a) => {
            let name = e.name(a);
            Ok(match name {
                "pi" => Num::Float(std::f64::consts::PI),
                "e" => Num::Float(std::f64::consts::E),
                "inf" | "infinite" => Num::Float(f64::INFINITY),
                "nan" => Num::Float(f64::NAN),
                "epsilon" => Num::Float(f64::EPSILON),
                "max_tagged_integer" => Num::Int((1 << 60) - 1),
                "random" => Num::Float(0.5),
                _ => return Err(err(e, format!("unknown arithmetic constant `{name}`"))),
            })
        }
        Cell::Functor(f, 1) => {
            let name = e.name(f).to_string();
            let x = eval(e, d + 1)?;
            unary(e, &name, x)
        }
        Cell::Functor(f, 2) if f == crate::ir::symbol::sym::DOT => {
            // "a" style one-element code lists: [X] evaluates X.
            eval(e, d + 1)
        }
        Cell::Functor(f, 2) => {
            let name = e.name(f).to_string();
            let x = eval(e, d + 1)?;
            let y = eval(e, d + 2)?;
            binary(e, &name, x, y)
        }
        Cell::Functor(f, n) => Err(err(
            e,
            format!("unknown arithmetic function `{}/{}`", e.name(f), n),
        )),
        Cell::Str(s) => Err(err(
            e,
            format!("a string \"{}\" is not a number", e.name(s)),
        )),
        Cell::Var(_) => unreachable!("templates are instantiated before evaluation"),
    }
}

fn unary(e: &Engine, name: &str, x: Num) -> Result<Num, Halt> {
    use Num::{Float, Int};
    let f = x.as_f64();
    Ok(match (name, x) {
        ("-", Int(i)) => Int(i.checked_neg().ok_or_else(|| overflow(e, "-"))?),
        ("-", Float(v)) => Float(-v),
        ("+", v) => v,
        ("abs", Int(i)) => Int(i.checked_abs().ok_or_else(|| overflow(e, "abs"))?),
        ("abs", Float(v)) => Float(v.abs()),
        ("sign", Int(i)) => Int(i.signum()),
        ("sign", Float(v)) => Int(if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }),
        ("\\", v) => Int(!int_of(e, v, "\\")?),
        ("integer", Int(i)) => Int(i),
        ("integer", Float(v)) => float_to_int(e, v.trunc())?,
        ("float", v) => Float(v.as_f64()),
        ("float_integer_part", Int(i)) => Int(i),
        ("float_integer_part", Float(v)) => float_to_int(e, v.trunc())?,
        ("float_fractional_part", Int(_)) => Int(0),
        ("float_fractional_part", Float(v)) => Float(v.fract()),
        ("ceiling", Int(i)) => Int(i),
        ("ceiling", Float(v)) => float_to_int(e, v.ceil())?,
        ("floor", Int(i)) => Int(i),
        ("floor", Float(v)) => float_to_int(e, v.floor())?,
        ("round", Int(i)) => Int(i),
        ("round", Float(v)) => float_to_int(e, v.round_ties_even())?,
        ("truncate", Int(i)) => Int(i),
        ("truncate", Float(v)) => float_to_int(e, v.trunc())?,
        ("exp", _) => Float(f.exp()),
        ("log", _) => {
            if f <= 0.0 {
                return Err(err(e, format!("math domain error: log({f})")));
            }
            Float(f.ln())
        }
        ("log10", _) => Float(f.log10()),
        ("log2", _) => Float(f.log2()),
        ("sqrt", _) => {
            if f < 0.0 {
                return Err(err(e, format!("math domain error: sqrt({f})")));
            }
            Float(f.sqrt())
        }
        ("sin", _) => Float(f.sin()),
        ("cos", _) => Float(f.cos()),
        ("tan", _) => Float(f.tan()),
        ("asin", _) => Float(f.asin()),
        ("acos", _) => Float(f.acos()),
        ("atan", _) => Float(f.atan()),
        ("sinh", _) => Float(f.sinh()),
        ("cosh", _) => Float(f.cosh()),
        ("tanh", _) => Float(f.tanh()),
        ("asinh", _) => Float(f.asinh()),
        ("acosh", _) => Float(f.acosh()),
        ("atanh", _) => Float(f.atanh()),
        _ => return Err(err(e, format!("unknown arithmetic function `{name}/1`"))),
    })
}

fn binary(e: &Engine, name: &str, x: Num, y: Num) -> Result<Num, Halt> {
    use Num::{Float, Int};
    let (fx, fy) = (x.as_f64(), y.as_f64());
    let zero_div = || err(e, "division by zero".to_string());
    Ok(match (name, x, y) {
        ("+", Int(a), Int(b)) => Int(a.checked_add(b).ok_or_else(|| overflow(e, "+"))?),
        ("-", Int(a), Int(b)) => Int(a.checked_sub(b).ok_or_else(|| overflow(e, "-"))?),
        ("*", Int(a), Int(b)) => Int(a.checked_mul(b).ok_or_else(|| overflow(e, "*"))?),
        ("+", _, _) => Float(fx + fy),
        ("-", _, _) => Float(fx - fy),
        ("*", _, _) => Float(fx * fy),
        ("/", _, _) => {
            if fy == 0.0 {
                return Err(zero_div());
            }
            Float(fx / fy)
        }
        ("//" | "div", Int(a), Int(b)) => {
            if b == 0 {
                return Err(zero_div());
            }
            Int(floor_div(a, b).ok_or_else(|| overflow(e, name))?)
        }
        ("mod" | "rem", Int(a), Int(b)) => {
            if b == 0 {
                return Err(zero_div());
            }
            // Python's `%` (the sign of the divisor); never overflows (MIN mod -1 is 0).
            Int(a
                .checked_rem_euclid(b)
                .map_or(0, |r| if r != 0 && b < 0 { r + b } else { r }))
        }
        ("//" | "div" | "mod" | "rem", _, _) => {
            return Err(err(e, format!("`{name}` needs integer arguments")))
        }
        ("**", Int(a), Int(b)) if b >= 0 => Int(int_pow(e, a, b)?),
        ("^", Int(a), Int(b)) => {
            if b < 0 {
                if a == 1 || a == -1 {
                    Int(if b % 2 == 0 { 1 } else { a })
                } else {
                    return Err(err(
                        e,
                        "`^` with a negative exponent needs a float base".into(),
                    ));
                }
            } else {
                Int(int_pow(e, a, b)?)
            }
        }
        ("**" | "^", _, _) => Float(fx.powf(fy)),
        ("min", _, _) => {
            if fy < fx {
                y
            } else {
                x
            }
        }
        ("max", _, _) => {
            if fy > fx {
                y
            } else {
                x
            }
        }
        ("atan" | "atan2", _, _) => Float(fx.atan2(fy)),
        ("log", _, _) => Float(fy.ln() / fx.ln()),
        ("/\\", a, b) => Int(int_of(e, a, name)? & int_of(e, b, name)?),
        ("\\/", a, b) => Int(int_of(e, a, name)? | int_of(e, b, name)?),
        ("xor", a, b) => Int(int_of(e, a, name)? ^ int_of(e, b, name)?),
        ("<<", a, b) => Int(shift_left(e, int_of(e, a, name)?, int_of(e, b, name)?)?),
        (">>", a, b) => {
            let (a, b) = (int_of(e, a, name)?, int_of(e, b, name)?);
            if b < 0 {
                return Err(negative_shift(e));
            }
            Int(a >> b.min(63))
        }
        ("gcd", a, b) => {
            // On magnitudes (|MIN| does not fit in an i64, but the gcd usually does).
            let (mut a, mut b) = (
                int_of(e, a, name)?.unsigned_abs(),
                int_of(e, b, name)?.unsigned_abs(),
            );
            while b != 0 {
                (a, b) = (b, a % b);
            }
            Int(i64::try_from(a).map_err(|_| overflow(e, "gcd"))?)
        }
        ("copysign", _, _) => Float(fx.copysign(fy)),
        _ => return Err(err(e, format!("unknown arithmetic function `{name}/2`"))),
    })
}

/// Python's `//` (rounds towards minus infinity); `None` when the quotient does not fit
/// (`MIN // -1`).
fn floor_div(a: i64, b: i64) -> Option<i64> {
    let q = a.checked_div(b)?;
    Some(if (a % b != 0) && ((a < 0) != (b < 0)) {
        q - 1
    } else {
        q
    })
}

/// `a << b` as Python computes it, or an overflow error when the result needs more than 64
/// bits; a negative shift is an error, as in Python.
fn shift_left(e: &Engine, a: i64, b: i64) -> Result<i64, Halt> {
    if b < 0 {
        return Err(negative_shift(e));
    }
    if a == 0 {
        return Ok(0);
    }
    let shifted = (b < 64).then(|| a << b).filter(|r| r >> b == a);
    shifted.ok_or_else(|| overflow(e, "<<"))
}

fn negative_shift(e: &Engine) -> Halt {
    err(e, "negative shift count".into())
}

fn int_pow(e: &Engine, a: i64, b: i64) -> Result<i64, Halt> {
    let b = u32::try_from(b).map_err(|_| overflow(e, "**"))?;
    a.checked_pow(b).ok_or_else(|| overflow(e, "**"))
}

/// Numeric comparison (`<`, `=:=`, ...) of two evaluated expressions.
pub fn compare(x: Num, y: Num) -> std::cmp::Ordering {
    match (x, y) {
        (Num::Int(a), Num::Int(b)) => a.cmp(&b),
        _ => x
            .as_f64()
            .partial_cmp(&y.as_f64())
            .unwrap_or(std::cmp::Ordering::Less),
    }
}
