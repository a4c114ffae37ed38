//! Interned names: every atom and functor name is a [`Sym`], a `u32` index into the session's
//! [`Interner`]. Names the engine dispatches on are pre-interned at fixed indices (`sym::COMMA`…).

use rustc_hash::FxHashMap;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym(pub u32);

macro_rules! well_known {
    ($($name:ident = $text:expr,)*) => {
        /// Symbols with fixed indices, interned first by [`Interner::new`].
        pub mod sym {
            use super::Sym;
            well_known!(@consts 0u32, $($name,)*);
            pub(super) const TEXTS: &[&str] = &[$($text,)*];
        }
    };
    (@consts $n:expr, $name:ident, $($rest:ident,)*) => {
        pub const $name: Sym = Sym($n);
        well_known!(@consts $n + 1u32, $($rest,)*);
    };
    (@consts $n:expr,) => {};
}

well_known! {
    NIL = "[]",
    DOT = ".",
    COMMA = ",",
    SEMI = ";",
    ARROW = "->",
    SOFT_ARROW = "*->",
    NECK = ":-",
    NOT_PROVABLE = "\\+",
    NOT = "not",
    TRUE = "true",
    FALSE = "false",
    FAIL = "fail",
    CALL = "call",
    CHOICE = "$choice",
    QUERY = "query",
    EVIDENCE = "evidence",
    MINUS = "-",
    PLUS = "+",
    CURLY = "{}",
    SLASH = "/",
    EMPTY = "",
    CUT = "!",
    EQUALS = "=",
    COLON = ":",
    LIBRARY = "library",
    ERROR = "error",
}

/// Bidirectional map between names and [`Sym`]s; owned by one session (no global table).
///
/// Cheap to clone (the REPL clones the session for every input): the names interned before
/// the last [`Interner::freeze`] are shared behind an `Arc`, and a clone copies only the
/// names interned since.
#[derive(Clone, Debug)]
pub struct Interner {
    frozen: Arc<Names>,
    /// Numbered after the frozen names.
    recent: Names,
    /// Atoms the source writes in quotes they do not need (`'a'`, `'<'`), with that written
    /// form: answers print them so, as ProbLog does (see [`Interner::written_name`]).
    written_quoted: Arc<FxHashMap<Sym, Box<str>>>,
}

#[derive(Clone, Debug, Default)]
struct Names {
    map: FxHashMap<Box<str>, Sym>,
    names: Vec<Box<str>>,
}

/// Recent names past which [`Interner::intern`] freezes by itself (besides a quarter of the
/// frozen ones, so that freezing, a copy when the frozen names are shared, stays amortised).
const RECENT: usize = 1024;

impl Default for Interner {
    fn default() -> Self {
        Self::new()
    }
}

impl Interner {
    pub fn new() -> Interner {
        let mut interner = Interner {
            frozen: Arc::new(Names::default()),
            recent: Names::default(),
            written_quoted: Arc::default(),
        };
        for text in sym::TEXTS {
            interner.intern(text);
        }
        interner
    }

    pub fn intern(&mut self, name: &str) -> Sym {
        if let Some(s) = self.lookup(name) {
            return s;
        }
        let s = Sym(self.len() as u32);
        self.recent.names.push(name.into());
        self.recent.map.insert(name.into(), s);
        if self.recent.names.len() > RECENT.max(self.frozen.names.len() / 4) {
            self.freeze();
        }
        s
    }

    /// Moves the recent names to the shared part (copying it first when another clone
    /// shares it), so later clones need not copy them.
    pub fn freeze(&mut self) {
        if self.recent.names.is_empty() {
            return;
        }
        let recent = std::mem::take(&mut self.recent);
        let frozen = Arc::make_mut(&mut self.frozen);
        frozen.map.extend(recent.map);
        frozen.names.extend(recent.names);
    }

    pub fn lookup(&self, name: &str) -> Option<Sym> {
        self.frozen
            .map
            .get(name)
            .or_else(|| self.recent.map.get(name))
            .copied()
    }

    pub fn name(&self, s: Sym) -> &str {
        let frozen = self.frozen.names.len();
        match (s.0 as usize).checked_sub(frozen) {
            None => &self.frozen.names[s.0 as usize],
            Some(i) => &self.recent.names[i],
        }
    }

    /// Notes that the source writes atom `s` in quotes it does not need.
    pub fn mark_written_quoted(&mut self, s: Sym) {
        if !self.written_quoted.contains_key(&s) {
            let mut written = String::new();
            written.push('\'');
            written.push_str(self.name(s));
            written.push('\'');
            Arc::make_mut(&mut self.written_quoted).insert(s, written.into());
        }
    }

    /// The name of atom `s` as the source writes it: in quotes when it is written so although
    /// it needs none (`'a'`), as ProbLog prints it; otherwise its name.
    pub fn written_name(&self, s: Sym) -> &str {
        match self.written_quoted.get(&s) {
            Some(written) => written,
            None => self.name(s),
        }
    }

    /// The symbol of `name`, also when it is an atom's written form (`'a'` for `a`).
    pub fn lookup_written(&self, name: &str) -> Option<Sym> {
        self.lookup(name).or_else(|| {
            let s = self.lookup(name.strip_prefix('\'')?.strip_suffix('\'')?)?;
            self.written_quoted.contains_key(&s).then_some(s)
        })
    }

    /// Number of names interned so far (symbols are `0..len`).
    pub fn len(&self) -> usize {
        self.frozen.names.len() + self.recent.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// All names, for "did you mean" suggestions and completion.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.frozen
            .names
            .iter()
            .chain(&self.recent.names)
            .map(|n| &**n)
    }
}

#[cfg(test)]
mod tests {
    use super::{Interner, Sym};

    #[test]
    fn names_keep_their_symbols_across_freezes_and_clones() {
        let mut a = Interner::new();
        let base = a.len();
        let syms: Vec<Sym> = (0..3000).map(|i| a.intern(&format!("n{i}"))).collect();
        let mut b = a.clone();
        a.freeze();
        let extra = b.intern("only_in_b");
        assert_eq!(extra, Sym((base + 3000) as u32));
        assert_eq!(a.lookup("only_in_b"), None);
        for (i, &s) in syms.iter().enumerate() {
            let name = format!("n{i}");
            assert_eq!((a.name(s), b.name(s)), (name.as_str(), name.as_str()));
            assert_eq!((a.lookup(&name), b.lookup(&name)), (Some(s), Some(s)));
            assert_eq!(a.intern(&name), s);
        }
        assert_eq!(b.names().count(), b.len());
        assert_eq!(b.names().last(), Some("only_in_b"));
    }
}
