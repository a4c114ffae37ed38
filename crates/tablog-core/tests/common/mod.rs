//! Helpers shared by the core's property tests (`mod common;` in each test file that uses
//! them): `stratified_literal` and `derive`, the random body literals of the property tests and
//! the brute-force evaluation of one world (a stratified fixpoint) they are checked against.

use proptest::prelude::*;

/// A random body literal of a rule with head atom `head` (of `atoms` atoms): one of `options`,
/// an atom of the head's stratum or below (`atom(a, true)`), or an atom of a lower stratum
/// negated (`atom(a, false)`, where there is one), the options in that order.
#[allow(dead_code)]
pub fn stratified_literal<L: std::fmt::Debug + 'static>(
    head: usize,
    atoms: usize,
    stratum: impl Fn(usize) -> usize,
    mut options: Vec<BoxedStrategy<L>>,
    atom: fn(usize, bool) -> L,
) -> proptest::strategy::Union<BoxedStrategy<L>> {
    let s = stratum(head);
    let positive_atoms: Vec<usize> = (0..atoms).filter(|&a| stratum(a) <= s).collect();
    let negative_atoms: Vec<usize> = (0..atoms).filter(|&a| stratum(a) < s).collect();
    options.push(
        proptest::sample::select(positive_atoms)
            .prop_map(move |a| atom(a, true))
            .boxed(),
    );
    if !negative_atoms.is_empty() {
        options.push(
            proptest::sample::select(negative_atoms)
                .prop_map(move |a| atom(a, false))
                .boxed(),
        );
    }
    proptest::strategy::Union::new(options)
}

/// The atoms one world makes true: `rules` (head atom, body) fire stratum by stratum (strata
/// `0..strata`, `stratum` of an atom), each until nothing changes; `holds` says whether a
/// body literal holds, given the atoms derived so far.
#[allow(dead_code)]
pub fn derive<L, const N: usize>(
    rules: &[(usize, Vec<L>)],
    strata: usize,
    stratum: impl Fn(usize) -> usize,
    holds: impl Fn(&L, &[bool; N]) -> bool,
) -> [bool; N] {
    let mut truth = [false; N];
    for s in 0..strata {
        loop {
            let mut changed = false;
            for (h, body) in rules {
                if stratum(*h) != s || truth[*h] {
                    continue;
                }
                if body.iter().all(|l| holds(l, &truth)) {
                    truth[*h] = true;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
    truth
}
