//! The text side of learning: parameter keys read from ground heads, ProbLog-style parameter
//! names, ProbLog's completion of AD evidence, and the learned program (the model's source
//! with the learned numbers in place of the `t(...)` annotations).

use super::examples::{canonical, Example};
use super::{Learned, Tunable};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::pretty;
use crate::source::FileId;
use crate::syntax::{self, ast, token};
use crate::term::Term;
use rustc_hash::FxHashMap;

/// Separator of key values inside a parameter key.
const KEY_SEP: char = '\u{1f}';

/// One learned parameter of a tunable: the values of its key variables (the `X` of
/// `t(_, X)`, none for an unkeyed parameter) and the learned probability.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub key: Vec<Term>,
    pub value: f64,
}

/// The learned values, keyed by [`key_string`] texts, as [`Parameter`]s: `key_terms` pairs
/// each instance's key text with its terms (an unkeyed parameter's key is empty).
pub fn parameters<'a>(
    values: Vec<Vec<(String, f64)>>,
    key_terms: impl Iterator<Item = (&'a String, &'a [Term])>,
) -> Vec<Vec<Parameter>> {
    let terms: FxHashMap<&str, &[Term]> = key_terms.map(|(k, t)| (k.as_str(), t)).collect();
    let parameter = |(key, value): (String, f64)| Parameter {
        key: terms
            .get(key.as_str())
            .map_or_else(Vec::new, |t| t.to_vec()),
        value,
    };
    values
        .into_iter()
        .map(|vals| vals.into_iter().map(parameter).collect())
        .collect()
}

/// The key's values as one text (the parameters' map key).
pub fn key_string(values: &[Term]) -> String {
    let texts: Vec<String> = values.iter().map(canonical_term).collect();
    texts.join(&KEY_SEP.to_string())
}

/// The text [`canonical`] gives the term that `t`'s printed form reads as: names without the
/// quotes they carry (`'ann'` reads as `ann`), compounds in functional notation.
pub fn canonical_term(t: &Term) -> String {
    let mut out = String::new();
    write_canonical(&mut out, t);
    out
}

fn write_canonical(out: &mut String, t: &Term) {
    match t {
        Term::Atom(a) => pretty::write_atom(out, read_name(a)),
        Term::Var(v) => out.push_str(v),
        Term::Int(i) => out.push_str(&i.to_string()),
        Term::Float(x) => out.push_str(&pretty::format_float(*x)),
        Term::Str(s) => {
            out.push('"');
            out.push_str(s);
            out.push('"');
        }
        Term::Compound(f, args) => {
            pretty::write_atom(out, read_name(f));
            out.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(out, a);
            }
            out.push(')');
        }
    }
}

/// The name an atom's printed form reads back as.
fn read_name(name: &str) -> &str {
    pretty::carried_quotes(name).unwrap_or(name)
}

/// Binds the variables of `pattern` to the subterms of the ground atom `ground`.
fn bind(pattern: &ast::Term, ground: &Term, out: &mut FxHashMap<String, Term>) -> bool {
    match (&pattern.kind, ground) {
        (ast::TermKind::Var(v), _) => {
            if v.starts_with('_') {
                return true;
            }
            match out.get(v) {
                Some(prev) => canonical_term(prev) == canonical_term(ground),
                None => {
                    out.insert(v.clone(), ground.clone());
                    true
                }
            }
        }
        (ast::TermKind::Compound(f, a), Term::Compound(g, b)) => {
            f == read_name(g) && a.len() == b.len() && a.iter().zip(b).all(|(x, y)| bind(x, y, out))
        }
        (ast::TermKind::Atom(a), Term::Atom(b)) => a == read_name(b),
        (ast::TermKind::Int(i), Term::Int(j)) => i == j,
        (ast::TermKind::Float(x), Term::Float(y)) => x == y,
        (ast::TermKind::Str(s), Term::Str(t)) => s == t,
        _ => false,
    }
}

/// The key of a tunable's ground instance, read from the instance's ground head.
pub fn key_of(
    t: &Tunable,
    ground_head: Option<&Term>,
    instance_vars: Option<&Term>,
) -> Result<Vec<Term>, Vec<Diagnostic>> {
    if t.key_vars.is_empty() {
        return Ok(Vec::new());
    }
    let mut bound = FxHashMap::default();
    if let Some(h) = ground_head {
        if !bind(&t.atom, h, &mut bound) {
            return Err(internal(h));
        }
    }
    // A key variable the head lacks (`t(_, I)::pick :- item(I).`) takes its value from the
    // instance's bindings, the clause's variable list.
    let values = instance_vars
        .and_then(|v| v.list_items())
        .unwrap_or_default();
    t.key_vars
        .iter()
        .map(|v| {
            let from_body = || {
                let i = t.clause_vars.iter().position(|n| n == v)?;
                values
                    .get(i)
                    .filter(|x| x.is_ground())
                    .map(|x| (*x).clone())
            };
            bound.get(v).cloned().or_else(from_body).ok_or_else(|| {
                vec![Diagnostic::new(
                    ErrorClass::NonGroundProbabilisticClause,
                    "tablog::lfi::key_variable",
                    format!("the parameter key `{v}` is not bound by the clause"),
                )
                .at(t.annotation.span, "in this annotation")
                .help("a key variable of t(_, X) must be bound by the head or the body")]
            })
        })
        .collect()
}

fn internal(head: &Term) -> Vec<Diagnostic> {
    vec![Diagnostic::new(
        ErrorClass::UnsupportedFeature,
        "tablog::lfi::head",
        format!("cannot read the parameter key from `{head}`"),
    )]
}

/// The argument list of every head of an AD instance, given the ground atoms of the heads it
/// has (`known`: head index and atom): their bindings instantiate the other heads' patterns,
/// so a head whose variables only the body ties to the others' (`red(S); blue(T) :- S = T`)
/// is named once any head is (`None` where a variable stays unbound).
pub fn head_args(patterns: &[Option<&ast::Term>], known: &[(usize, Term)]) -> Vec<Option<String>> {
    let mut bound = FxHashMap::default();
    // Heads without a pattern (fixed probabilities beside tunable ones) name nothing.
    let known: Vec<(&ast::Term, &Term)> = known
        .iter()
        .filter_map(|(i, h)| Some((patterns.get(*i).copied().flatten()?, h)))
        .collect();
    let ok = !known.is_empty() && known.iter().all(|(p, h)| bind(p, h, &mut bound));
    patterns
        .iter()
        .map(|p| {
            let p = (*p)?;
            if !ok {
                return None;
            }
            let args = match p.callable() {
                Some((_, args)) => args,
                None => return Some(String::new()),
            };
            let mut out = String::from("(");
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&instantiate(a, &bound)?);
            }
            out.push(')');
            Some(out)
        })
        .collect()
}

/// The canonical text of `t` under `bound`, or `None` if a variable of it is unbound.
fn instantiate(t: &ast::Term, bound: &FxHashMap<String, Term>) -> Option<String> {
    match &t.kind {
        ast::TermKind::Var(v) => bound.get(v).map(canonical_term),
        ast::TermKind::Compound(f, args) => {
            let mut out = String::new();
            crate::ir::pretty::write_atom(&mut out, f);
            out.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&instantiate(a, bound)?);
            }
            out.push(')');
            Some(out)
        }
        _ => Some(canonical(t)),
    }
}

/// Writes `t` with the key variables replaced by `subst`; anonymous variables print as `_`.
fn write_substituted(out: &mut String, t: &ast::Term, subst: &FxHashMap<&str, String>) {
    match &t.kind {
        ast::TermKind::Var(v) if v.starts_with('_') => out.push('_'),
        ast::TermKind::Var(v) => out.push_str(subst.get(v.as_str()).unwrap_or(v)),
        ast::TermKind::Compound(f, args) if !(f == "." && args.len() == 2) => {
            crate::ir::pretty::write_atom(out, f);
            out.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_substituted(out, a, subst);
            }
            out.push(')');
        }
        _ => out.push_str(&canonical(t)),
    }
}

/// The text of each key variable's value.
fn substitution<'a>(t: &'a Tunable, key: &[Term]) -> FxHashMap<&'a str, String> {
    t.key_vars
        .iter()
        .map(String::as_str)
        .zip(key.iter().map(canonical_term))
        .collect()
}

/// ProbLog's name of a parameter: `t(_)::heads`, `t(0.5)::h`, `t(_,blue)::likes(X,blue)`: the
/// head's own annotation arguments, position by position, take the key's values.
pub fn parameter_name(t: &Tunable, key: &[Term]) -> String {
    let subst: FxHashMap<&str, String> = t
        .name_vars
        .iter()
        .zip(&t.key_layout)
        .filter_map(|(v, part)| {
            let value = match part {
                super::KeyPart::Var(i) => canonical_term(key.get(*i)?),
                super::KeyPart::Written(text) => text.clone(),
            };
            Some((v.as_deref()?, value))
        })
        .collect();
    let mut out = String::new();
    write_substituted(&mut out, &t.annotation, &subst);
    out.push_str("::");
    write_substituted(&mut out, &t.atom, &subst);
    out
}

/// `(functor, arity)` of an atom's canonical text.
fn signature(atom: &str) -> (String, usize) {
    match syntax::parse_term(FileId(0), atom) {
        Ok(t) => match t.callable() {
            Some((f, args)) => (f.to_string(), args.len()),
            None => (atom.to_string(), 0),
        },
        Err(_) => (atom.to_string(), 0),
    }
}

/// One AD's heads in an example: ground head text → observed value (`None`: unobserved).
type AdEvidence = Vec<(String, Option<bool>)>;

/// ProbLog's `infer_AD_values`: per example and tunable AD, when every head but one is
/// observed false and the last is unobserved, it is added as true; an AD observed all false
/// leaves the example as it is. Heads with variables are instantiated with the arguments of
/// observed atoms of another head's predicate (ProbLog's rule).
pub fn complete_ad_evidence(
    groups: &[Vec<&ast::Term>],
    tunables: &[Tunable],
    example: &Example,
) -> Example {
    let tunable_signatures: Vec<(String, usize)> = tunables
        .iter()
        .map(|t| signature(&canonical(&t.atom)))
        .collect();
    // Per AD: its ground heads (unobserved so far) or, for heads with variables, templates.
    let mut ads: Vec<(AdEvidence, Vec<(String, usize)>)> = groups
        .iter()
        .map(|heads| {
            let mut ground = Vec::new();
            let mut templates = Vec::new();
            for h in heads {
                let text = canonical(h);
                if has_var(h) {
                    templates.push(signature(&text));
                } else {
                    ground.push((text, None));
                }
            }
            (ground, templates)
        })
        .collect();
    let mut other: Vec<(String, bool)> = Vec::new();
    for (atom, value) in &example.atoms {
        let sig = signature(atom);
        if !tunable_signatures.contains(&sig) {
            set(&mut other, atom, *value);
            continue;
        }
        let args = args_text(atom);
        let ad = ads
            .iter_mut()
            .rev()
            .find(|(g, t)| t.contains(&sig) || g.iter().any(|(k, _)| signature(k) == sig));
        match ad {
            Some((ground, templates))
                if !templates.is_empty() || ground.iter().any(|(k, _)| k == atom) =>
            {
                match ground.iter_mut().find(|(k, _)| k == atom) {
                    Some((_, v)) if v.is_none() => *v = Some(*value),
                    Some(_) => set(&mut other, atom, *value),
                    None => {
                        ground.push((atom.clone(), Some(*value)));
                        for (f, _) in templates.iter().filter(|s| **s != sig) {
                            let sibling = format!("{}{}", f, args);
                            if !ground.iter().any(|(k, _)| *k == sibling) {
                                ground.push((sibling, None));
                            }
                        }
                    }
                }
            }
            _ => set(&mut other, atom, *value),
        }
    }
    let mut evidence: Vec<(String, bool)> = Vec::new();
    let mut any_ad = false;
    for (ground, templates) in &mut ads {
        let instances = if templates.is_empty() {
            vec![std::mem::take(ground)]
        } else {
            group_instances(ground, templates)
        };
        for mut d in instances {
            if d.is_empty() {
                continue;
            }
            any_ad = true;
            let falses = d.iter().filter(|(_, v)| *v == Some(false)).count();
            if falses == d.len() {
                // Inconsistent with an exhaustive AD: ProbLog then keeps the example as given.
                return example.clone();
            }
            if falses + 1 == d.len() {
                for (_, v) in d.iter_mut().filter(|(_, v)| v.is_none()) {
                    *v = Some(true);
                }
            }
            for (k, v) in d {
                if let Some(v) = v {
                    if !evidence.contains(&(k.clone(), v)) {
                        evidence.push((k, v));
                    }
                }
            }
        }
    }
    if !any_ad {
        return example.clone();
    }
    evidence.extend(other);
    Example::new(evidence)
}

fn set(list: &mut Vec<(String, bool)>, atom: &str, value: bool) {
    match list.iter_mut().find(|(k, _)| k == atom) {
        Some(slot) => slot.1 = value,
        None => list.push((atom.to_string(), value)),
    }
}

fn has_var(t: &ast::Term) -> bool {
    match &t.kind {
        ast::TermKind::Var(_) => true,
        ast::TermKind::Compound(_, a) => a.iter().any(has_var),
        _ => false,
    }
}

/// The `(args...)` part of an atom's canonical text (empty for a constant).
fn args_text(atom: &str) -> String {
    match atom.find('(') {
        Some(i) => atom[i..].to_string(),
        None => String::new(),
    }
}

/// Splits observed heads of a first-order AD into instances by their arguments.
fn group_instances(ground: &AdEvidence, templates: &[(String, usize)]) -> Vec<AdEvidence> {
    let mut out: Vec<AdEvidence> = Vec::new();
    for (k, v) in ground {
        if let Some(d) = out.iter_mut().find(|d| d.iter().any(|(x, _)| x == k)) {
            if let Some(slot) = d.iter_mut().find(|(x, _)| x == k) {
                slot.1 = *v;
            }
            continue;
        }
        let args = args_text(k);
        // Heads of one predicate give one key here: ProbLog then sees a single head.
        let mut d: AdEvidence = Vec::new();
        for (f, _) in templates {
            let key = format!("{f}{args}");
            if !d.iter().any(|(x, _)| *x == key) {
                d.push((key, None));
            }
        }
        match d.iter_mut().find(|(x, _)| x == k) {
            Some(slot) => slot.1 = *v,
            None => d.push((k.clone(), *v)),
        }
        out.push(d);
    }
    out
}

/// `%.15g`-style: ProbLog prints learned weights rounded to 15 decimals, Python-style.
fn weight_text(w: f64) -> String {
    crate::ir::pretty::format_float(crate::ir::pretty::problog_round(w))
}

/// The model's source text with every `t(...)::` replaced by its learned value; a clause with
/// keyed parameters (`t(_, X)`) becomes one copy per key, with the key substituted.
pub fn learned_program(source: &str, file: FileId, learned: &Learned) -> String {
    let mut by_clause: Vec<(crate::source::Span, Vec<usize>)> = Vec::new();
    for (k, t) in learned.tunables.iter().enumerate() {
        match by_clause.iter_mut().find(|(s, _)| *s == t.clause_span) {
            Some((_, v)) => v.push(k),
            None => by_clause.push((t.clause_span, vec![k])),
        }
    }
    by_clause.sort_by_key(|(s, _)| s.start);
    let mut out = String::new();
    let mut at = 0usize;
    for (span, members) in by_clause {
        let (start, end) = (span.start as usize, span.end as usize);
        out.push_str(&source[at..start]);
        let keyed = members
            .iter()
            .any(|&k| !learned.tunables[k].key_vars.is_empty());
        let keys: Vec<&[Term]> = if keyed {
            let mut keys: Vec<&[Term]> = Vec::new();
            for &k in &members {
                for p in &learned.values[k] {
                    if !keys.contains(&p.key.as_slice()) {
                        keys.push(&p.key);
                    }
                }
            }
            keys
        } else {
            vec![&[]]
        };
        let copies: Vec<String> = keys
            .iter()
            .map(|key| rewrite_clause(source, file, start, end, &members, learned, key))
            .collect();
        out.push_str(&copies.join(if keyed { ".\n" } else { "" }));
        at = end;
    }
    out.push_str(&source[at..]);
    out
}

/// One copy of the clause `source[start..end]` for `key`.
fn rewrite_clause(
    source: &str,
    file: FileId,
    start: usize,
    end: usize,
    members: &[usize],
    learned: &Learned,
    key: &[Term],
) -> String {
    let text = &source[start..end];
    // Replacements: each annotation `t(...)::` by `value::`, and key variables by their values.
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    for &k in members {
        let t = &learned.tunables[k];
        let value = learned.values[k]
            .iter()
            .find(|p| p.key == key)
            .map_or(t.start, |p| p.value);
        let from = t.annotation.span.start as usize - start;
        let to = t.atom.span.start as usize - start;
        edits.push((from, to, format!("{}::", weight_text(value))));
    }
    let subst: FxHashMap<&str, String> = members
        .first()
        .map(|&k| substitution(&learned.tunables[k], key))
        .unwrap_or_default();
    if !subst.is_empty() {
        let (tokens, _) = token::tokenize(file, text);
        for (s, tok, e) in tokens {
            if let token::Tok::Var(v) = tok {
                if let Some(val) = subst.get(v.as_str()) {
                    if !edits.iter().any(|(a, b, _)| (*a..*b).contains(&s)) {
                        edits.push((s, e, val.clone()));
                    }
                }
            }
        }
    }
    edits.sort_by_key(|(a, _, _)| *a);
    let mut out = String::new();
    let mut at = 0;
    for (a, b, with) in edits {
        out.push_str(&text[at..a]);
        out.push_str(&with);
        at = b;
    }
    out.push_str(&text[at..]);
    out
}
