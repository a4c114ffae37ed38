//! Factors: tables over a few discrete variables, and the one operation elimination needs,
//! multiplying a bucket of factors while summing one variable out.

/// A variable of the factor graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) struct VarId(pub u32);

/// A table over `scope` (sorted, distinct), the last variable varying fastest.
#[derive(Clone, Debug)]
pub(super) struct Factor {
    pub scope: Vec<VarId>,
    pub table: Vec<f64>,
}

/// The stride of each variable of `scope` in its table (the last one 1).
fn strides(scope: &[VarId], domains: &[u32]) -> Vec<usize> {
    let mut out = vec![0; scope.len()];
    let mut s = 1;
    for (k, v) in scope.iter().enumerate().rev() {
        out[k] = s;
        s *= domains[v.0 as usize] as usize;
    }
    out
}

/// The variables of `bucket` but `var`, sorted: the scope of its product with `var` summed out.
fn result_scope(bucket: &[Factor], var: VarId) -> Vec<VarId> {
    let mut scope: Vec<VarId> = bucket
        .iter()
        .flat_map(|f| f.scope.iter().copied())
        .filter(|&v| v != var)
        .collect();
    scope.sort_unstable();
    scope.dedup();
    scope
}

fn size(scope: &[VarId], domains: &[u32]) -> usize {
    scope
        .iter()
        .map(|v| domains[v.0 as usize] as usize)
        .product()
}

impl Factor {
    pub fn new(scope: Vec<VarId>, domains: &[u32], table: Vec<f64>) -> Factor {
        debug_assert_eq!(table.len(), size(&scope, domains));
        Factor { scope, table }
    }

    /// The 0/1 factor of a relation: 1 where `holds` says so, given each variable's value.
    pub fn indicator(
        scope: Vec<VarId>,
        domains: &[u32],
        holds: impl Fn(&dyn Fn(VarId) -> u32) -> bool,
    ) -> Factor {
        let n = size(&scope, domains);
        let strides = strides(&scope, domains);
        let table = (0..n)
            .map(|i| {
                let value_of = |v: VarId| {
                    let k = scope.iter().position(|&s| s == v).expect("in scope");
                    (i / strides[k] % domains[v.0 as usize] as usize) as u32
                };
                if holds(&value_of) {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        Factor { scope, table }
    }

    /// Entries of the table [`Factor::sum_out`] builds.
    pub fn sum_out_size(bucket: &[Factor], var: VarId, domains: &[u32]) -> usize {
        size(&result_scope(bucket, var), domains)
    }

    /// The product of `bucket` (factors that all have `var`) with `var` summed out, and the
    /// multiply-adds it took. The result's entries are visited in order, each summing over
    /// `var`'s values, so the factors' positions advance once per entry.
    pub fn sum_out(bucket: &[Factor], var: VarId, domains: &[u32]) -> (Factor, u64) {
        let scope = result_scope(bucket, var);
        let digits: Vec<usize> = scope
            .iter()
            .map(|v| domains[v.0 as usize] as usize)
            .collect();
        let values = domains[var.0 as usize] as usize;
        // Each factor's stride for each digit of the result (0 where it does not vary), and
        // for `var`.
        let (factor_strides, var_strides): (Vec<Vec<usize>>, Vec<usize>) = bucket
            .iter()
            .map(|f| {
                let own = strides(&f.scope, domains);
                let at = |u: &VarId| f.scope.iter().position(|s| s == u).map_or(0, |k| own[k]);
                (scope.iter().map(at).collect(), at(&var))
            })
            .unzip();
        let size: usize = digits.iter().product();
        let mut table = vec![0.0; size];
        let mut counter = vec![0usize; scope.len()];
        let mut index = vec![0usize; bucket.len()];
        for entry in table.iter_mut() {
            let mut sum = 0.0;
            for x in 0..values {
                let mut p = 1.0;
                for ((f, &i), &vs) in bucket.iter().zip(&index).zip(&var_strides) {
                    p *= f.table[i + x * vs];
                }
                sum += p;
            }
            *entry = sum;
            // The next entry: the last digit fastest.
            for d in (0..scope.len()).rev() {
                counter[d] += 1;
                for (i, s) in index.iter_mut().zip(&factor_strides) {
                    *i += s[d];
                }
                if counter[d] < digits[d] {
                    break;
                }
                counter[d] = 0;
                for (i, s) in index.iter_mut().zip(&factor_strides) {
                    *i -= s[d] * digits[d];
                }
            }
        }
        let ops = (size * values * bucket.len()) as u64;
        (Factor { scope, table }, ops)
    }

    /// Divides the table by its largest entry (when positive), so that long products stay
    /// within floating point range; elimination needs only ratios.
    pub fn normalise(&mut self) {
        let top = self.table.iter().copied().fold(0.0, f64::max);
        if top > 0.0 && top.is_finite() {
            for x in &mut self.table {
                *x /= top;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summing_out_multiplies_and_marginalises() {
        let domains = [2, 3];
        let (a, b) = (VarId(0), VarId(1));
        let fa = Factor::new(vec![a], &domains, vec![0.25, 0.75]);
        let fab = Factor::new(vec![a, b], &domains, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let (fb, ops) = Factor::sum_out(&[fa.clone(), fab.clone()], a, &domains);
        assert_eq!(fb.scope, vec![b]);
        assert_eq!(
            fb.table,
            vec![0.25 + 0.75 * 4.0, 0.5 + 0.75 * 5.0, 0.75 + 0.75 * 6.0]
        );
        assert_eq!(ops, 12);
        let (fa2, _) = Factor::sum_out(&[fab], b, &domains);
        assert_eq!(fa2.table, vec![6.0, 15.0]);
        let ind = Factor::indicator(vec![a, b], &domains, |v| v(a) == 1 && v(b) == 2);
        assert_eq!(ind.table, vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    }
}
