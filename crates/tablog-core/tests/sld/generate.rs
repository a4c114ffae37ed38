//! Random small ProbLog programs with non-ground calls: a seed → the program's text (for
//! tablog) and its parts (for the oracle).
//!
//! Base predicates: the probabilistic atoms `x` and `y`, probabilistic facts `f/1` and `e/2`,
//! deterministic facts `d/1` and an annotated disjunction over `c/1`. Derived predicates
//! `p0 ... pN` of arity 1 or 2 call base predicates and lower derived ones, sometimes
//! themselves; their clauses have partially bound heads, repeated head variables, bodies
//! that bind variables late, `var/1`, `nonvar/1`, `==`, `\==`, `\=`, `\+`, and
//! `findall/3` + `sort/2`; some have a probability and a ground head. The queries ask
//! non-ground and partly bound calls, and a rule `s :- ...` wraps one; sometimes a ground
//! atom is evidence.

use super::interpreter::{Clause, Term};

/// xorshift64*: a small deterministic generator.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// A probability in tenths, 0.1 ..= 0.9.
    fn tenths(&mut self) -> u32 {
        1 + self.below(9) as u32
    }
}

const CONSTANTS: [&str; 3] = ["a", "b", "k"];

/// One independent probabilistic choice: its outcomes (probability, clause made true); with
/// probability `1 - sum` none of them holds.
pub struct Choice {
    pub outcomes: Vec<(f64, Clause)>,
}

pub struct Program {
    pub text: String,
    /// Clauses present in every world.
    pub clauses: Vec<Clause>,
    pub choices: Vec<Choice>,
    pub queries: Vec<Term>,
    pub evidence: Option<(Term, bool)>,
    /// Some derived predicate calls itself.
    pub recursive: bool,
}

fn show_clause(c: &Clause) -> String {
    if c.body.is_empty() {
        format!("{}.", show(&c.head))
    } else {
        let body: Vec<String> = c.body.iter().map(show).collect();
        format!("{} :- {}.", show(&c.head), body.join(", "))
    }
}

/// A term in ProbLog syntax, variables as `V<n>`.
fn show(t: &Term) -> String {
    match t {
        Term::Var(v) => format!("V{v}"),
        Term::Compound(op, args)
            if args.len() == 2 && ["=", "\\=", "==", "\\=="].contains(&op.as_str()) =>
        {
            format!("{} {op} {}", show(&args[0]), show(&args[1]))
        }
        Term::Compound(op, args) if op == "\\+" => format!("\\+ {}", show(&args[0])),
        Term::Compound(name, args) => {
            let args: Vec<String> = args.iter().map(show).collect();
            format!("{name}({})", args.join(", "))
        }
        other => other.to_string(),
    }
}

fn constant(rng: &mut Rng) -> Term {
    Term::atom(CONSTANTS[rng.below(CONSTANTS.len())])
}

struct ClauseBuilder {
    nvars: usize,
    /// Variables that occur so far (head and earlier goals).
    known: Vec<usize>,
}

impl ClauseBuilder {
    fn fresh(&mut self) -> usize {
        self.nvars += 1;
        self.nvars - 1
    }

    /// An argument of a call: a variable seen before, a new one (kept), a constant, or `_`.
    fn argument(&mut self, rng: &mut Rng) -> Term {
        self.argument_in(rng, [40, 60, 85])
    }

    /// An argument drawn with these cumulative percentages: below `odds[0]` a variable seen
    /// before (if any), below `odds[1]` a new kept one, below `odds[2]` a constant, else `_`.
    fn argument_in(&mut self, rng: &mut Rng, odds: [usize; 3]) -> Term {
        let r = rng.below(100);
        if r < odds[0] && !self.known.is_empty() {
            Term::Var(*rng.pick(&self.known))
        } else if r < odds[1] {
            let v = self.fresh();
            self.known.push(v);
            Term::Var(v)
        } else if r < odds[2] {
            constant(rng)
        } else {
            Term::Var(self.fresh())
        }
    }

    fn known_or_fresh(&mut self, rng: &mut Rng) -> Term {
        if self.known.is_empty() {
            let v = self.fresh();
            self.known.push(v);
            Term::Var(v)
        } else {
            Term::Var(*rng.pick(&self.known))
        }
    }
}

/// A predicate callable from a clause: name and arity.
type Pred = (String, usize);

fn call(b: &mut ClauseBuilder, rng: &mut Rng, pred: &Pred) -> Term {
    let args = (0..pred.1).map(|_| b.argument(rng)).collect();
    Term::compound(&pred.0, args)
}

fn goal(b: &mut ClauseBuilder, rng: &mut Rng, lower: &[Pred], own: Option<&Pred>) -> Vec<Term> {
    let bin = |op: &str, x: Term, y: Term| Term::compound(op, vec![x, y]);
    match rng.below(100) {
        0..=34 => {
            let p = rng_pick_pred(rng, lower).clone();
            vec![call(b, rng, &p)]
        }
        35..=41 => {
            let p = own
                .cloned()
                .unwrap_or_else(|| rng_pick_pred(rng, lower).clone());
            vec![call(b, rng, &p)]
        }
        42..=51 => {
            let v = b.known_or_fresh(rng);
            let other = if rng.chance(60) {
                constant(rng)
            } else {
                b.known_or_fresh(rng)
            };
            vec![bin("=", v, other)]
        }
        52..=69 => {
            let v = b.known_or_fresh(rng);
            let test = match rng.below(6) {
                0 => Term::compound("var", vec![v]),
                1 => Term::compound("nonvar", vec![v]),
                2 => {
                    let w = b.known_or_fresh(rng);
                    bin("==", v, w)
                }
                3 => bin("==", v, constant(rng)),
                4 => bin("\\==", v, constant(rng)),
                _ => bin("\\=", v, constant(rng)),
            };
            vec![test]
        }
        70..=79 => {
            let p = rng_pick_pred(rng, lower).clone();
            let inner = call(b, rng, &p);
            vec![Term::compound("\\+", vec![inner])]
        }
        80..=89 => {
            // findall(T, q(..T..), L), sort(L, S): the set of T's values.
            let p = rng_pick_pred(rng, lower).clone();
            if p.1 == 0 {
                return vec![Term::atom(&p.0)];
            }
            let t = b.fresh();
            let slot = rng.below(p.1);
            let args = (0..p.1)
                .map(|i| {
                    if i == slot {
                        Term::Var(t)
                    } else {
                        b.argument(rng)
                    }
                })
                .collect();
            let (l, s) = (b.fresh(), b.fresh());
            b.known.push(s);
            vec![
                Term::compound(
                    "findall",
                    vec![Term::Var(t), Term::compound(&p.0, args), Term::Var(l)],
                ),
                Term::compound("sort", vec![Term::Var(l), Term::Var(s)]),
            ]
        }
        _ => vec![Term::atom(if rng.chance(50) { "x" } else { "y" })],
    }
}

/// The clause with `dom(V)` appended for each of its variables, and its negations and
/// collections replaced by `true` (their local variables would stay unbound).
fn ground_by_dom(mut c: Clause) -> Clause {
    let mut body: Vec<Term> = Vec::new();
    for g in c.body.drain(..) {
        let local =
            matches!(&g, Term::Compound(n, _) if n == "\\+" || n == "findall" || n == "sort");
        if !local {
            body.push(g);
        }
    }
    let mut vars = Vec::new();
    for t in std::iter::once(&c.head).chain(&body) {
        collect_vars(t, &mut vars);
    }
    body.extend(
        vars.into_iter()
            .map(|v| Term::compound("dom", vec![Term::Var(v)])),
    );
    if body.is_empty() {
        body.push(Term::atom("true"));
    }
    Clause { head: c.head, body }
}

fn collect_vars(t: &Term, out: &mut Vec<usize>) {
    match t {
        Term::Var(v) if !out.contains(v) => out.push(*v),
        Term::Compound(_, args) => args.iter().for_each(|a| collect_vars(a, out)),
        _ => {}
    }
}

fn rng_pick_pred<'a>(rng: &mut Rng, preds: &'a [Pred]) -> &'a Pred {
    rng.pick(preds)
}

fn derived_clause(rng: &mut Rng, head: &Pred, lower: &[Pred], recursive: bool) -> Clause {
    let mut b = ClauseBuilder {
        nvars: 0,
        known: Vec::new(),
    };
    let args = (0..head.1)
        .map(|_| b.argument_in(rng, [25, 65, 85]))
        .collect();
    let mut body = Vec::new();
    for _ in 0..1 + rng.below(3) {
        body.extend(goal(&mut b, rng, lower, recursive.then_some(head)));
    }
    Clause {
        head: Term::compound(&head.0, args),
        body,
    }
}

/// `name(V0, ...) :- fail.`
fn failing(name: &str, arity: usize) -> Clause {
    Clause {
        head: Term::compound(name, (0..arity).map(Term::Var).collect()),
        body: vec![Term::atom("fail")],
    }
}

fn base_program(
    rng: &mut Rng,
    clauses: &mut Vec<Clause>,
    choices: &mut Vec<Choice>,
    text: &mut String,
) {
    let fact = |t: Term| Clause {
        head: t,
        body: Vec::new(),
    };
    for name in ["x", "y"] {
        let p = rng.tenths();
        text.push_str(&format!("0.{p}::{name}.\n"));
        choices.push(Choice {
            outcomes: vec![(p as f64 / 10.0, fact(Term::atom(name)))],
        });
    }
    let mut some_f = false;
    for c in CONSTANTS {
        if rng.chance(60) {
            let p = rng.tenths();
            text.push_str(&format!("0.{p}::f({c}).\n"));
            choices.push(Choice {
                outcomes: vec![(
                    p as f64 / 10.0,
                    fact(Term::compound("f", vec![Term::atom(c)])),
                )],
            });
            some_f = true;
        }
    }
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for _ in 0..rng.below(3) {
        let pair = (rng.below(3), rng.below(3));
        if pairs.contains(&pair) {
            continue;
        }
        pairs.push(pair);
        let p = rng.tenths();
        let (s, t) = (CONSTANTS[pair.0], CONSTANTS[pair.1]);
        text.push_str(&format!("0.{p}::e({s}, {t}).\n"));
        choices.push(Choice {
            outcomes: vec![(
                p as f64 / 10.0,
                fact(Term::compound("e", vec![Term::atom(s), Term::atom(t)])),
            )],
        });
    }
    let mut some_d = false;
    for c in CONSTANTS {
        if rng.chance(50) {
            let f = fact(Term::compound("d", vec![Term::atom(c)]));
            text.push_str(&format!("{}\n", show_clause(&f)));
            clauses.push(f);
            some_d = true;
        }
    }
    let (pa, pb) = (1 + rng.below(5) as u32, 1 + rng.below(4) as u32);
    let (ca, cb) = (CONSTANTS[rng.below(3)], CONSTANTS[rng.below(3)]);
    if ca != cb {
        text.push_str(&format!("0.{pa}::c({ca}); 0.{pb}::c({cb}).\n"));
        choices.push(Choice {
            outcomes: vec![
                (
                    pa as f64 / 10.0,
                    fact(Term::compound("c", vec![Term::atom(ca)])),
                ),
                (
                    pb as f64 / 10.0,
                    fact(Term::compound("c", vec![Term::atom(cb)])),
                ),
            ],
        });
    } else {
        text.push_str(&format!("0.{pa}::c({ca}).\n"));
        choices.push(Choice {
            outcomes: vec![(
                pa as f64 / 10.0,
                fact(Term::compound("c", vec![Term::atom(ca)])),
            )],
        });
    }
    // A predicate without facts still has a definition (so no call is unknown).
    for (name, arity, has) in [
        ("f", 1, some_f),
        ("e", 2, !pairs.is_empty()),
        ("d", 1, some_d),
    ] {
        if !has {
            let c = failing(name, arity);
            text.push_str(&format!("{}\n", show_clause(&c)));
            clauses.push(c);
        }
    }
    // The worlds where a probabilistic predicate has no fact still define it.
    for (name, arity) in [("x", 0), ("y", 0), ("f", 1), ("e", 2), ("c", 1)] {
        clauses.push(failing(name, arity));
    }
    for c in CONSTANTS {
        let f = fact(Term::compound("dom", vec![Term::atom(c)]));
        text.push_str(&format!("{}\n", show_clause(&f)));
        clauses.push(f);
    }
}

pub fn program(seed: u64) -> Program {
    let mut rng = Rng::new(seed);
    let (mut clauses, mut choices, mut text) = (Vec::new(), Vec::new(), String::new());
    base_program(&mut rng, &mut clauses, &mut choices, &mut text);
    let mut preds: Vec<Pred> = vec![
        ("x".into(), 0),
        ("y".into(), 0),
        ("f".into(), 1),
        ("e".into(), 2),
        ("d".into(), 1),
        ("c".into(), 1),
    ];
    let derived = 2 + rng.below(3);
    let mut recursive = false;
    let mut heads: Vec<Pred> = Vec::new();
    for i in 0..derived {
        let head: Pred = (format!("p{i}"), 1 + rng.below(2));
        let own = i > 0 && rng.chance(25);
        recursive |= own;
        for j in 0..1 + rng.below(3) {
            // The first clause never recurses, so a recursive predicate has a base case.
            let c = derived_clause(&mut rng, &head, &preds, own && j > 0);
            if rng.chance(14) {
                // A probabilistic rule or annotated disjunction with variables: the body
                // (calls and tests only) binds them, `dom/1` grounds what it leaves, and every
                // ground instance of the clause is its own choice.
                let rule = ground_by_dom(derived_clause(&mut rng, &head, &preds, false));
                let (p, q) = (rng.tenths(), 1 + rng.below(9 - 1) as u32);
                if rng.chance(50) || q + p > 10 {
                    text.push_str(&format!("0.{p}::{}\n", show_clause(&rule)));
                    choices.push(Choice {
                        outcomes: vec![(p as f64 / 10.0, rule)],
                    });
                } else {
                    // A second head: the same predicate with the arguments swapped or a
                    // constant in place of one.
                    let mut other = rule.clone();
                    if let Term::Compound(_, args) = &mut other.head {
                        if args.len() == 2 {
                            args.swap(0, 1);
                        } else {
                            args[0] = constant(&mut rng);
                        }
                    }
                    let heads =
                        format!("0.{p}::{}; 0.{q}::{}", show(&rule.head), show(&other.head));
                    let body: Vec<String> = rule.body.iter().map(show).collect();
                    text.push_str(&format!("{heads} :- {}.\n", body.join(", ")));
                    choices.push(Choice {
                        outcomes: vec![(p as f64 / 10.0, rule), (q as f64 / 10.0, other)],
                    });
                }
            } else if rng.chance(12) {
                // A probabilistic rule: ground head, body of ground calls of 0-ary or
                // lower predicates.
                let p = rng.tenths();
                let head_t =
                    Term::compound(&head.0, (0..head.1).map(|_| constant(&mut rng)).collect());
                let callee = rng_pick_pred(&mut rng, &preds).clone();
                let body = vec![Term::compound(
                    &callee.0,
                    (0..callee.1).map(|_| constant(&mut rng)).collect(),
                )];
                let rule = Clause { head: head_t, body };
                text.push_str(&format!("0.{p}::{}\n", show_clause(&rule)));
                choices.push(Choice {
                    outcomes: vec![(p as f64 / 10.0, rule)],
                });
            } else {
                text.push_str(&format!("{}\n", show_clause(&c)));
                clauses.push(c);
            }
        }
        // Worlds without the predicate's probabilistic rules still define it.
        clauses.push(failing(&head.0, head.1));
        preds.push(head.clone());
        heads.push(head);
    }
    // Queries: the two highest derived predicates through `q<i>(V...) :- p<i>(V...),
    // dom(V)...` (so the answers are ground while the calls of `p<i>` are not), sometimes
    // partly bound, and a rule that wraps a call.
    let mut queries = Vec::new();
    for head in heads.iter().rev().take(2) {
        let vars: Vec<Term> = (0..head.1).map(Term::Var).collect();
        let mut body = vec![Term::compound(&head.0, vars.clone())];
        body.extend(vars.iter().map(|v| Term::compound("dom", vec![v.clone()])));
        let q = format!("q{}", &head.0[1..]);
        let wrapper = Clause {
            head: Term::compound(&q, vars),
            body,
        };
        text.push_str(&format!("{}\n", show_clause(&wrapper)));
        clauses.push(wrapper);
        let args = (0..head.1)
            .map(|v| {
                if rng.chance(25) {
                    constant(&mut rng)
                } else {
                    Term::Var(v)
                }
            })
            .collect();
        queries.push(Term::compound(&q, args));
    }
    let wrapped = rng.pick(&heads).clone();
    let wrap = Clause {
        head: Term::atom("s"),
        body: vec![Term::compound(
            &wrapped.0,
            (0..wrapped.1).map(Term::Var).collect(),
        )],
    };
    text.push_str(&format!("{}\n", show_clause(&wrap)));
    clauses.push(wrap);
    queries.push(Term::atom("s"));
    for q in &queries {
        text.push_str(&format!("query({}).\n", show(q)));
    }
    let evidence = rng.chance(30).then(|| {
        let p = rng.pick(&heads).clone();
        let atom = Term::compound(&p.0, (0..p.1).map(|_| constant(&mut rng)).collect());
        (atom, rng.chance(60))
    });
    if let Some((atom, value)) = &evidence {
        text.push_str(&format!("evidence({}, {value}).\n", show(atom)));
    }
    Program {
        text,
        clauses,
        choices,
        queries,
        evidence,
        recursive,
    }
}
