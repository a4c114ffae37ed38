//! Interned names: every atom and functor name is a [`Sym`], a `u32` index into the session's
//! [`Interner`]. Names the engine dispatches on are pre-interned at fixed indices (`sym::COMMA`…).

use rustc_hash::FxHashMap;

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
#[derive(Clone, Debug)]
pub struct Interner {
    map: FxHashMap<Box<str>, Sym>,
    names: Vec<Box<str>>,
}

impl Default for Interner {
    fn default() -> Self {
        Self::new()
    }
}

impl Interner {
    pub fn new() -> Interner {
        let mut interner = Interner { map: FxHashMap::default(), names: Vec::new() };
        for text in sym::TEXTS {
            interner.intern(text);
        }
        interner
    }

    pub fn intern(&mut self, name: &str) -> Sym {
        if let Some(&s) = self.map.get(name) {
            return s;
        }
        let s = Sym(self.names.len() as u32);
        self.names.push(name.into());
        self.map.insert(name.into(), s);
        s
    }

    pub fn lookup(&self, name: &str) -> Option<Sym> {
        self.map.get(name).copied()
    }

    pub fn name(&self, s: Sym) -> &str {
        &self.names[s.0 as usize]
    }

    /// Number of names interned so far (symbols are `0..len`).
    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// All names, for "did you mean" suggestions and completion.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(|n| &**n)
    }
}
