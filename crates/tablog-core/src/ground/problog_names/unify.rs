//! ProbLog's values and unification for [`super`]: `engine_unify.py`'s functions on values
//! whose variables are ProbLog's integers, each step as ProbLog takes it (insertion-ordered
//! substitutions, new variables below a context's lowest), so that the numbers come out as
//! ProbLog's do.

use crate::ir::symbol::Sym;
use rustc_hash::FxHashMap;

/// Term depth past which the interpreter gives up (its functions recurse on terms).
pub(super) const MAX_DEPTH: usize = 200;

/// A ProbLog value: `Anon` is its `None`, `Var(n)` its integer variables (negative in a
/// context, a clause slot from 0 in a clause), `Named(k)` the `Var('V_k')` object of a clause
/// that `clause/2` returns.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(super) enum V {
    Anon,
    Var(i64),
    Named(u32),
    Atom(Sym),
    Int(i64),
    Float(u64),
    Str(Sym),
    App(Sym, Vec<V>),
}

/// Why a step stopped: ProbLog's `UnifyError` (the derivation fails), or the interpreter gave
/// up (the caller keeps its own numbering).
#[derive(Debug, PartialEq)]
pub(super) enum Stop {
    Fail,
    GiveUp,
}

pub(super) type R<T> = Result<T, Stop>;

/// A failed unification as `None`; giving up stays an error.
pub(super) fn unless_failed<T>(r: R<T>) -> R<Option<T>> {
    match r {
        Ok(v) => Ok(Some(v)),
        Err(Stop::Fail) => Ok(None),
        Err(Stop::GiveUp) => Err(Stop::GiveUp),
    }
}

/// A variable as a key of a substitution (ProbLog's dicts are keyed by ints, `None` and
/// `Var` objects alike).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Key {
    Anon,
    Int(i64),
    Named(u32),
}

/// A substitution that keeps its keys in insertion order, as ProbLog's dicts do (the order in
/// which a call return visits them decides which new variable gets which number).
#[derive(Default)]
pub(super) struct Subst(pub(super) Vec<(Key, V)>);

impl Subst {
    pub(super) fn get(&self, k: &Key) -> Option<&V> {
        self.0.iter().find(|(key, _)| key == k).map(|(_, v)| v)
    }
    pub(super) fn insert(&mut self, k: Key, v: V) {
        match self.0.iter_mut().find(|(key, _)| *key == k) {
            Some(slot) => slot.1 = v,
            None => self.0.push((k, v)),
        }
    }
}

impl V {
    pub(super) fn is_var(&self) -> bool {
        matches!(self, V::Anon | V::Var(_) | V::Named(_))
    }
    pub(super) fn key(&self) -> Option<Key> {
        match self {
            V::Anon => Some(Key::Anon),
            V::Var(n) => Some(Key::Int(*n)),
            V::Named(k) => Some(Key::Named(*k)),
            _ => None,
        }
    }
    pub(super) fn is_ground(&self) -> bool {
        match self {
            V::App(_, args) => args.iter().all(V::is_ground),
            v => !v.is_var(),
        }
    }
    /// Whether `self` and `other` have ProbLog's same signature (name and arity, or value).
    pub(super) fn same_signature(&self, other: &V) -> bool {
        match (self, other) {
            (V::App(f, a), V::App(g, b)) => f == g && a.len() == b.len(),
            (a, b) => a == b,
        }
    }
    pub(super) fn contains(&self, var: &V) -> bool {
        match self {
            V::App(_, args) => args.iter().any(|a| a.contains(var)),
            v => v == var,
        }
    }
    pub(super) fn for_each_int_var(&self, f: &mut impl FnMut(i64)) {
        match self {
            V::Var(n) => f(*n),
            V::App(_, args) => args.iter().for_each(|a| a.for_each_int_var(f)),
            _ => {}
        }
    }
    pub(super) fn has_named(&self) -> bool {
        match self {
            V::Named(_) => true,
            V::App(_, args) => args.iter().any(V::has_named),
            _ => false,
        }
    }
    pub(super) fn depth(&self) -> usize {
        match self {
            V::App(_, args) => 1 + args.iter().map(V::depth).max().unwrap_or(0),
            _ => 0,
        }
    }
    /// ProbLog's `Term.apply(subst)`: every variable (also `None`) replaced by `subst`'s value.
    pub(super) fn apply(&self, subst: &mut impl FnMut(&V) -> R<V>) -> R<V> {
        match self {
            V::App(f, args) => {
                if self.is_ground() {
                    return Ok(self.clone());
                }
                let args = args.iter().map(|a| a.apply(subst)).collect::<R<Vec<_>>>()?;
                Ok(V::App(*f, args))
            }
            v if v.is_var() => subst(v),
            v => Ok(v.clone()),
        }
    }
}

/// `unify_value`: unifies two values of one context, recording bindings in `sv`.
pub(super) fn unify_value(v1: &V, v2: &V, sv: &mut Subst) -> R<V> {
    if v1.is_var() && v2.is_var() {
        if v1 == v2 {
            return Ok(v1.clone());
        }
        if *v1 == V::Anon {
            return Ok(v2.clone());
        }
        if *v2 == V::Anon {
            return Ok(v1.clone());
        }
        let (k1, k2) = (v1.key().ok_or(Stop::GiveUp)?, v2.key().ok_or(Stop::GiveUp)?);
        let s1 = sv.get(&k1).cloned().unwrap_or(V::Anon);
        let s2 = sv.get(&k2).cloned().unwrap_or(V::Anon);
        let mut value = unify_value(&s1, &s2, sv)?;
        if value == V::Anon {
            value = match (v1, v2) {
                (V::Var(a), V::Var(b)) => V::Var(*a.max(b)),
                _ => return Err(Stop::GiveUp),
            };
        }
        if *v1 != value {
            sv.insert(k1, value.clone());
        }
        if *v2 != value {
            sv.insert(k2, value.clone());
        }
        return Ok(value);
    }
    if v1.is_var() || v2.is_var() {
        let (var, other) = if v1.is_var() { (v1, v2) } else { (v2, v1) };
        if *var == V::Anon {
            return Ok(other.clone());
        }
        if other.contains(var) {
            return Err(Stop::GiveUp);
        }
        let k = var.key().ok_or(Stop::GiveUp)?;
        let bound = sv.get(&k).cloned().unwrap_or(V::Anon);
        let value = unify_value(&bound, other, sv)?;
        sv.insert(k, value.clone());
        return Ok(value);
    }
    if !v1.same_signature(v2) {
        return Err(Stop::Fail);
    }
    match (v1, v2) {
        (V::App(f, a), V::App(_, b)) => {
            let args = a
                .iter()
                .zip(b)
                .map(|(x, y)| unify_value(x, y, sv))
                .collect::<R<Vec<_>>>()?;
            check_depth(V::App(*f, args))
        }
        _ => Ok(v1.clone()),
    }
}

pub(super) fn check_depth(v: V) -> R<V> {
    if v.depth() > MAX_DEPTH {
        Err(Stop::GiveUp)
    } else {
        Ok(v)
    }
}

/// ProbLog's `_VarTranslateWrapper`: a lookup of an unknown variable makes a new one below
/// `min_var`.
struct Translate {
    pub(super) base: Subst,
    pub(super) min_var: i64,
}

impl Translate {
    pub(super) fn get_or_new(&mut self, k: Key) -> V {
        if let Some(v) = self.base.get(&k) {
            return v.clone();
        }
        self.min_var -= 1;
        let v = V::Var(self.min_var);
        self.base.insert(k, v.clone());
        v
    }
}

/// `unify_value_dc`: unifies a call argument `v1` with a result value `v2` of another context.
fn unify_value_dc(v1: &V, v2: &V, sv: &mut Translate, tv: &mut Subst) -> R<()> {
    if v1.is_var() && v2.is_var() {
        if *v1 == V::Anon || *v2 == V::Anon {
            return Ok(());
        }
        let (k1, k2) = (v1.key().ok_or(Stop::GiveUp)?, v2.key().ok_or(Stop::GiveUp)?);
        let s2 = tv.get(&k2).cloned().unwrap_or_else(|| v2.clone());
        if s2 == *v2 {
            match sv.base.get(&k1).cloned() {
                None | Some(V::Anon) => {
                    sv.base.insert(k1, v2.clone());
                }
                Some(s1) => {
                    unify_value(&s1, v2, tv)?;
                }
            }
            Ok(())
        } else {
            unify_value_dc(v1, &s2, sv, tv)
        }
    } else if v1.is_var() {
        if *v1 == V::Anon {
            return Ok(());
        }
        let k1 = v1.key().ok_or(Stop::GiveUp)?;
        match sv.base.get(&k1).cloned() {
            None | Some(V::Anon) => {
                sv.base.insert(k1, v2.clone());
            }
            Some(s1) if s1.is_var() => {
                if v2.contains(&s1) {
                    return Err(Stop::GiveUp);
                }
                if s1 != *v2 {
                    tv.insert(s1.key().ok_or(Stop::GiveUp)?, v2.clone());
                }
                sv.base.insert(k1, v2.clone());
            }
            Some(s1) => {
                let value = unify_value(&s1, v2, tv)?;
                sv.base.insert(k1, value);
            }
        }
        Ok(())
    } else if v2.is_var() {
        let k2 = v2.key().ok_or(Stop::GiveUp)?;
        match tv.get(&k2).cloned() {
            None | Some(V::Anon) => {
                let value = v1.apply(&mut |v| match v.key() {
                    Some(k) => Ok(sv.get_or_new(k)),
                    None => Err(Stop::GiveUp),
                })?;
                tv.insert(k2, value);
                Ok(())
            }
            Some(s2) if s2.is_var() => Ok(()),
            Some(s2) => unify_value_dc(v1, &s2, sv, tv),
        }
    } else if v1.same_signature(v2) {
        if let (V::App(_, a), V::App(_, b)) = (v1, v2) {
            for (x, y) in a.iter().zip(b) {
                unify_value_dc(x, y, sv, tv)?;
            }
        }
        Ok(())
    } else {
        Err(Stop::Fail)
    }
}

/// `context_min_var`: the lowest variable of a context (0 if none).
pub(super) fn context_min_var(context: &[V]) -> R<i64> {
    let mut min = 0;
    for c in context {
        if c.has_named() {
            return Err(Stop::GiveUp);
        }
        c.for_each_int_var(&mut |n| min = min.min(n));
    }
    Ok(min)
}

/// A callee variable's caller variable (`None`: an anonymous slot of the caller).
pub(super) type BackToCaller = FxHashMap<i64, Option<i64>>;

/// `substitute_call_args`: a call's arguments renumbered from -1 in the callee, and the
/// translation back (callee variable → caller variable, `None` for an anonymous slot).
pub(super) fn substitute_call_args(terms: &[V], context: &[V]) -> R<(Vec<V>, BackToCaller)> {
    struct Wrapper<'c> {
        context: &'c [V],
        numbers: FxHashMap<(bool, i64), i64>,
        translate: BackToCaller,
        count: i64,
    }
    impl Wrapper<'_> {
        fn number(&mut self, key: (bool, i64)) -> i64 {
            if let Some(&v) = self.numbers.get(&key) {
                return v;
            }
            self.count -= 1;
            self.numbers.insert(key, self.count);
            self.count
        }
        fn lookup(&mut self, key: &V) -> R<V> {
            match key {
                V::Anon => Ok(V::Anon),
                V::Var(n) if *n < 0 => {
                    let value = self.number((false, *n));
                    self.translate.insert(value, Some(*n));
                    Ok(V::Var(value))
                }
                V::Var(slot) => {
                    let value = self
                        .context
                        .get(*slot as usize)
                        .ok_or(Stop::GiveUp)?
                        .clone();
                    match value {
                        V::Anon => {
                            let v = self.number((true, *slot));
                            self.translate.insert(v, None);
                            Ok(V::Var(v))
                        }
                        V::Var(n) => {
                            let v = self.number((false, n));
                            self.translate.insert(v, Some(n));
                            Ok(V::Var(v))
                        }
                        V::Named(_) => Err(Stop::GiveUp),
                        value => value.apply(&mut |v| self.lookup(v)),
                    }
                }
                V::Named(_) => Err(Stop::GiveUp),
                _ => Err(Stop::GiveUp),
            }
        }
    }
    let mut w = Wrapper {
        context,
        numbers: FxHashMap::default(),
        translate: FxHashMap::default(),
        count: 0,
    };
    let mut out = Vec::with_capacity(terms.len());
    for t in terms {
        out.push(match t {
            V::Anon => {
                w.count -= 1;
                V::Var(w.count)
            }
            V::Var(_) => w.lookup(t)?,
            t => {
                // Term.apply(cw): `None` inside a compound stays `None`.
                t.apply(&mut |v| w.lookup(v))?
            }
        });
    }
    Ok((out, w.translate))
}

/// `unify_call_return`: a callee's result brought back into the caller's context.
pub(super) fn unify_call_return(
    result: &[V],
    call_args: &[V],
    context: &[V],
    var_translate: &BackToCaller,
    min_var: i64,
) -> R<Vec<V>> {
    let mut sv = Translate {
        base: Subst::default(),
        min_var,
    };
    let mut tv = Subst::default();
    for (r, c) in result.iter().zip(call_args) {
        if !c.is_ground() {
            unify_value_dc(c, r, &mut sv, &mut tv)?;
        }
    }
    // {k: tv.get(v, v)}; then each value's variables through tv, new ones below min_var;
    // then the keys through the call's translation (a later key that maps onto an earlier
    // one overwrites its value in place, as a dict does).
    let mut tvw = Translate {
        base: tv,
        min_var: sv.min_var,
    };
    let through_tv: Vec<(Key, V)> = sv
        .base
        .0
        .into_iter()
        .map(|(k, v)| match v.key().and_then(|vk| tvw.base.get(&vk)) {
            Some(bound) => (k, bound.clone()),
            None => (k, v),
        })
        .collect();
    let mut back = Subst::default();
    for (k, v) in through_tv {
        let v = v.apply(&mut |x| x.key().map(|k| tvw.get_or_new(k)).ok_or(Stop::GiveUp))?;
        let k = match k {
            Key::Int(n) => match var_translate.get(&n) {
                Some(Some(m)) => Key::Int(*m),
                Some(None) => Key::Anon,
                None => Key::Int(n),
            },
            k => k,
        };
        back.insert(k, v);
    }
    let mut back = Translate {
        base: back,
        min_var: tvw.min_var,
    };
    context
        .iter()
        .map(|c| match c {
            V::Anon => Ok(V::Anon),
            c => c
                .apply(&mut |x| x.key().map(|k| back.get_or_new(k)).ok_or(Stop::GiveUp))
                .and_then(check_depth),
        })
        .collect()
}
