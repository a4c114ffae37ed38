//! A plain SLD interpreter for one possible world: clauses and a goal → the goal's answers.
//!
//! The test oracle of `sld_oracle.rs`, written apart from the engine on purpose: no tables, no
//! shared code, terms as trees with a binding array and a trail. Depth-first, clauses in
//! order; a call that is a variant of one of its ancestors is pruned (the ancestor finds
//! the same answers by a shorter derivation), so positive recursion terminates. It knows
//! only the builtins the generator writes: `true fail , ; = \= == \== var nonvar \+
//! findall/3 sort/2`, and `'$choice'(Group, Outcome, Vars)`, true when the world gives the
//! ground instance `Vars` of choice group `Group` that outcome (a world is decided lazily: a
//! choice it does not fix yet stops the run and names itself, see `sld_oracle.rs`).

use std::collections::BTreeMap;
use std::fmt;

#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Term {
    Var(usize),
    Atom(String),
    Compound(String, Vec<Term>),
}

impl Term {
    pub fn atom(name: &str) -> Term {
        Term::Atom(name.to_string())
    }

    pub fn compound(name: &str, args: Vec<Term>) -> Term {
        if args.is_empty() {
            Term::atom(name)
        } else {
            Term::Compound(name.to_string(), args)
        }
    }

    fn list(items: Vec<Term>) -> Term {
        items
            .into_iter()
            .rev()
            .fold(Term::atom("[]"), |tail, head| {
                Term::Compound(".".into(), vec![head, tail])
            })
    }

    fn max_var(&self) -> Option<usize> {
        match self {
            Term::Var(v) => Some(*v),
            Term::Compound(_, args) => args.iter().filter_map(Term::max_var).max(),
            _ => None,
        }
    }
}

/// ProbLog's printed form of a ground term (`p(a,[b,k])`).
impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Term::Var(v) => write!(f, "_G{v}"),
            Term::Atom(a) => write!(f, "{a}"),
            Term::Compound(name, args) if name == "." && args.len() == 2 => {
                write!(f, "[{}", args[0])?;
                let mut tail = &args[1];
                while let Term::Compound(n, a) = tail {
                    if n != "." || a.len() != 2 {
                        break;
                    }
                    write!(f, ",{}", a[0])?;
                    tail = &a[1];
                }
                match tail {
                    Term::Atom(a) if a == "[]" => write!(f, "]"),
                    other => write!(f, "|{other}]"),
                }
            }
            Term::Compound(name, args) => {
                write!(f, "{name}(")?;
                for (i, a) in args.iter().enumerate() {
                    if i > 0 {
                        write!(f, ",")?;
                    }
                    write!(f, "{a}")?;
                }
                write!(f, ")")
            }
        }
    }
}

/// A clause with its variables numbered from 0.
#[derive(Clone, Debug)]
pub struct Clause {
    pub head: Term,
    pub body: Vec<Term>,
}

impl Clause {
    fn nvars(&self) -> usize {
        std::iter::once(&self.head)
            .chain(&self.body)
            .filter_map(Term::max_var)
            .max()
            .map_or(0, |m| m + 1)
    }
}

/// Why a run gave no verdict.
#[derive(Debug, PartialEq, Eq)]
pub enum Undecided {
    /// More resolution steps than the budget.
    Steps,
    /// A goal the interpreter does not know.
    Unknown(String),
    /// The world does not fix this choice yet: its group and its instance.
    Need(usize, String),
    /// A choice reached with unbound variables.
    NonGroundChoice,
}

/// The clauses of one world, by predicate.
pub struct Machine {
    clauses: BTreeMap<(String, usize), std::rc::Rc<[Clause]>>,
    bindings: Vec<Option<Term>>,
    trail: Vec<usize>,
    /// The predicates of the calls being run, outermost first.
    ancestors: Vec<(String, usize)>,
    max_nesting: usize,
    steps: u64,
    max_steps: u64,
    /// An error met inside a continuation, passed out by stopping the search.
    pending: Option<Undecided>,
    /// The outcome of each choice instance decided so far (`usize::MAX`: none holds).
    pub world: BTreeMap<String, usize>,
}

type Flow = Result<bool, Undecided>;

impl Machine {
    pub fn new(clauses: &[Clause], max_nesting: usize, max_steps: u64) -> Machine {
        let mut by_pred: BTreeMap<(String, usize), Vec<Clause>> = BTreeMap::new();
        for c in clauses {
            let key = functor(&c.head).expect("clause heads are callable");
            by_pred.entry(key).or_default().push(c.clone());
        }
        Machine {
            clauses: by_pred.into_iter().map(|(k, v)| (k, v.into())).collect(),
            bindings: Vec::new(),
            trail: Vec::new(),
            ancestors: Vec::new(),
            max_nesting,
            steps: 0,
            max_steps,
            pending: None,
            world: BTreeMap::new(),
        }
    }

    /// Every distinct answer (the goal with its bindings, fully resolved) in order of discovery.
    pub fn answers(&mut self, goal: &Term) -> Result<Vec<Term>, Undecided> {
        self.bindings.clear();
        self.trail.clear();
        self.steps = 0;
        let base = self.bindings.len();
        let goal = self.rename(goal, base, goal.max_var().map_or(0, |m| m + 1));
        let mut out: Vec<Term> = Vec::new();
        self.solve(vec![goal.clone()], &mut |m| {
            let a = m.resolve(&goal);
            if !out.contains(&a) {
                out.push(a);
            }
            false
        })?;
        Ok(out)
    }

    fn fresh(&mut self, n: usize) -> usize {
        let base = self.bindings.len();
        self.bindings.resize(base + n, None);
        base
    }

    fn rename(&mut self, t: &Term, base: usize, n: usize) -> Term {
        if base + n > self.bindings.len() {
            self.bindings.resize(base + n, None);
        }
        shift(t, base)
    }

    fn deref(&self, t: &Term) -> Term {
        let mut t = t.clone();
        while let Term::Var(v) = t {
            match &self.bindings[v] {
                Some(b) => t = b.clone(),
                None => return t,
            }
        }
        t
    }

    /// The term with every bound variable replaced by its value.
    pub fn resolve(&self, t: &Term) -> Term {
        match self.deref(t) {
            Term::Compound(n, args) => {
                Term::Compound(n, args.iter().map(|a| self.resolve(a)).collect())
            }
            other => other,
        }
    }

    fn bind(&mut self, v: usize, t: Term) {
        self.bindings[v] = Some(t);
        self.trail.push(v);
    }

    fn undo(&mut self, mark: usize) {
        while self.trail.len() > mark {
            let v = self.trail.pop().unwrap();
            self.bindings[v] = None;
        }
    }

    fn unify(&mut self, a: &Term, b: &Term) -> bool {
        let (a, b) = (self.deref(a), self.deref(b));
        match (&a, &b) {
            (Term::Var(x), Term::Var(y)) if x == y => true,
            (Term::Var(x), _) => {
                self.bind(*x, b);
                true
            }
            (_, Term::Var(y)) => {
                self.bind(*y, a);
                true
            }
            (Term::Compound(f, xs), Term::Compound(g, ys)) => {
                f == g && xs.len() == ys.len() && xs.iter().zip(ys).all(|(x, y)| self.unify(x, y))
            }
            _ => a == b,
        }
    }

    /// Solves the goals left to right; `on_solution` returns true to stop. Ok(true) if stopped.
    fn solve(
        &mut self,
        goals: Vec<Term>,
        on_solution: &mut dyn FnMut(&mut Machine) -> bool,
    ) -> Flow {
        self.steps += 1;
        if self.steps > self.max_steps {
            return Err(Undecided::Steps);
        }
        let Some((first, rest)) = goals.split_first() else {
            return Ok(on_solution(self));
        };
        let rest = rest.to_vec();
        let goal = self.deref(first);
        let then = |mut front: Vec<Term>, rest: &[Term]| {
            front.extend_from_slice(rest);
            front
        };
        let (name, args) = match &goal {
            Term::Atom(a) => (a.as_str(), &[][..]),
            Term::Compound(n, a) => (n.as_str(), &a[..]),
            other => return Err(Undecided::Unknown(format!("call of {other}"))),
        };
        match (name, args.len()) {
            ("true", 0) => self.solve(rest, on_solution),
            ("fail", 0) | ("false", 0) => Ok(false),
            (",", 2) => self.solve(then(args.to_vec(), &rest), on_solution),
            (";", 2) => {
                if self.solve(then(vec![args[0].clone()], &rest), on_solution)? {
                    return Ok(true);
                }
                self.solve(then(vec![args[1].clone()], &rest), on_solution)
            }
            ("=", 2) => {
                let mark = self.trail.len();
                let r = if self.unify(&args[0], &args[1]) {
                    self.solve(rest, on_solution)
                } else {
                    Ok(false)
                };
                self.undo(mark);
                r
            }
            ("\\=", 2) => {
                let mark = self.trail.len();
                let unifiable = self.unify(&args[0], &args[1]);
                self.undo(mark);
                if unifiable {
                    Ok(false)
                } else {
                    self.solve(rest, on_solution)
                }
            }
            ("==", 2) | ("\\==", 2) => {
                let same = self.resolve(&args[0]) == self.resolve(&args[1]);
                if same == (name == "==") {
                    self.solve(rest, on_solution)
                } else {
                    Ok(false)
                }
            }
            ("var", 1) | ("nonvar", 1) => {
                let is_var = matches!(self.deref(&args[0]), Term::Var(_));
                if is_var == (name == "var") {
                    self.solve(rest, on_solution)
                } else {
                    Ok(false)
                }
            }
            ("\\+", 1) => {
                let mark = self.trail.len();
                let found = self.solve(vec![args[0].clone()], &mut |_| true)?;
                self.undo(mark);
                if found {
                    Ok(false)
                } else {
                    self.solve(rest, on_solution)
                }
            }
            ("$choice", 3) => {
                let vars = self.resolve(&args[2]);
                if vars.max_var().is_some() {
                    return Err(Undecided::NonGroundChoice);
                }
                let number = |t: &Term| match t {
                    Term::Atom(a) => a.parse::<usize>().expect("a number"),
                    _ => panic!("choice numbers are atoms"),
                };
                let (group, outcome) = (number(&args[0]), number(&args[1]));
                let key = format!("{group}/{vars}");
                match self.world.get(&key) {
                    None => Err(Undecided::Need(group, key)),
                    Some(&o) if o == outcome => self.solve(rest, on_solution),
                    Some(_) => Ok(false),
                }
            }
            ("findall", 3) => {
                let mut items = Vec::new();
                let mark = self.trail.len();
                let template = args[0].clone();
                self.solve(vec![args[1].clone()], &mut |m| {
                    items.push(m.resolve(&template));
                    false
                })?;
                self.undo(mark);
                // Collected instances have their own fresh variables.
                let items: Vec<Term> = items.iter().map(|t| self.freshen(t)).collect();
                self.unify_then(&args[2], &Term::list(items), rest, on_solution)
            }
            ("sort", 2) => {
                let Some(mut items) = self.list_items(&args[0]) else {
                    return Err(Undecided::Unknown("sort/2 of a partial list".into()));
                };
                if items.iter().any(|t| t.max_var().is_some()) {
                    return Err(Undecided::Unknown("sort/2 of non-ground terms".into()));
                }
                items.sort_by(standard_order);
                items.dedup();
                self.unify_then(&args[1], &Term::list(items), rest, on_solution)
            }
            _ => self.call_user(goal.clone(), rest, on_solution),
        }
    }

    fn unify_then(
        &mut self,
        a: &Term,
        b: &Term,
        rest: Vec<Term>,
        on_solution: &mut dyn FnMut(&mut Machine) -> bool,
    ) -> Flow {
        let mark = self.trail.len();
        let r = if self.unify(a, b) {
            self.solve(rest, on_solution)
        } else {
            Ok(false)
        };
        self.undo(mark);
        r
    }

    /// A copy of a resolved term with its variables renamed apart.
    fn freshen(&mut self, t: &Term) -> Term {
        let mut map: BTreeMap<usize, usize> = BTreeMap::new();
        self.freshen_with(t, &mut map)
    }

    fn freshen_with(&mut self, t: &Term, map: &mut BTreeMap<usize, usize>) -> Term {
        match t {
            Term::Var(v) => {
                let next = match map.get(v) {
                    Some(&n) => n,
                    None => {
                        let n = self.fresh(1);
                        map.insert(*v, n);
                        n
                    }
                };
                Term::Var(next)
            }
            Term::Compound(n, args) => Term::Compound(
                n.clone(),
                args.iter().map(|a| self.freshen_with(a, map)).collect(),
            ),
            other => other.clone(),
        }
    }

    fn list_items(&self, t: &Term) -> Option<Vec<Term>> {
        let mut out = Vec::new();
        let mut t = self.deref(t);
        loop {
            match t {
                Term::Atom(ref a) if a == "[]" => return Some(out),
                Term::Compound(ref n, ref a) if n == "." && a.len() == 2 => {
                    out.push(self.resolve(&a[0]));
                    t = self.deref(&a[1]);
                }
                _ => return None,
            }
        }
    }

    fn call_user(
        &mut self,
        goal: Term,
        rest: Vec<Term>,
        on_solution: &mut dyn FnMut(&mut Machine) -> bool,
    ) -> Flow {
        let key = functor(&goal).expect("callable");
        if self.ancestors.iter().filter(|a| **a == key).count() >= self.max_nesting {
            return Ok(false);
        }
        let Some(clauses) = self.clauses.get(&key).cloned() else {
            return Err(Undecided::Unknown(format!("{}/{}", key.0, key.1)));
        };
        for clause in clauses.iter() {
            let base = self.fresh(clause.nvars());
            let head = shift(&clause.head, base);
            let mark = self.trail.len();
            if self.unify(&goal, &head) {
                let body: Vec<Term> = clause.body.iter().map(|b| shift(b, base)).collect();
                // The body runs with this call as an ancestor; the rest of the caller's goals
                // run after it returns, without it.
                let depth = self.ancestors.len();
                self.ancestors.push(key.clone());
                let mut stopped = false;
                let r = {
                    let mut k = |m: &mut Machine| -> bool {
                        let saved = m.ancestors.split_off(depth);
                        let r = m.solve(rest.clone(), on_solution);
                        m.ancestors.extend(saved);
                        match r {
                            Ok(s) => {
                                stopped = s;
                                s
                            }
                            Err(e) => {
                                m.pending = Some(e);
                                true
                            }
                        }
                    };
                    self.solve(body, &mut k)
                };
                self.ancestors.truncate(depth);
                self.undo(mark);
                if let Some(e) = self.pending.take() {
                    return Err(e);
                }
                r?;
                if stopped {
                    return Ok(true);
                }
            } else {
                self.undo(mark);
            }
        }
        Ok(false)
    }
}

fn functor(t: &Term) -> Option<(String, usize)> {
    match t {
        Term::Atom(a) => Some((a.clone(), 0)),
        Term::Compound(n, args) => Some((n.clone(), args.len())),
        _ => None,
    }
}

fn shift(t: &Term, base: usize) -> Term {
    match t {
        Term::Var(v) => Term::Var(v + base),
        Term::Compound(n, args) => {
            Term::Compound(n.clone(), args.iter().map(|a| shift(a, base)).collect())
        }
        other => other.clone(),
    }
}

/// The standard order of ground terms: atoms by name, then compounds by arity,
/// name and arguments.
fn standard_order(a: &Term, b: &Term) -> std::cmp::Ordering {
    fn rank(t: &Term) -> u8 {
        match t {
            Term::Var(_) => 0,
            Term::Atom(_) => 2,
            Term::Compound(..) => 3,
        }
    }
    match (a, b) {
        (Term::Atom(x), Term::Atom(y)) => x.cmp(y),
        (Term::Compound(f, xs), Term::Compound(g, ys)) => xs
            .len()
            .cmp(&ys.len())
            .then_with(|| f.cmp(g))
            .then_with(|| {
                xs.iter()
                    .zip(ys)
                    .map(|(x, y)| standard_order(x, y))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            }),
        _ => rank(a).cmp(&rank(b)),
    }
}
