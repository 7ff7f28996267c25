//! Pareto dominance, non-dominated filtering, hypervolume and the compromise-choice rule
//! (thesis 6.3: "a solution is called Pareto optimal or non-dominated if the value of an
//! objective function cannot be improved without worsening the value of other objective
//! functions"). Minimisation throughout.

/// `a` dominates `b` (minimisation): `a_i <= b_i` for all `i` and `a_i < b_i` for at least one.
/// Infinite objectives (failed evaluations) compare as ordinary values: `[inf, inf]` is dominated
/// by every finite point and does not dominate another `[inf, inf]`. NaN never dominates and is
/// never dominated (the driver replaces NaN by +inf before it gets here).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    debug_assert_eq!(a.len(), b.len());
    let mut strictly = false;
    for (x, y) in a.iter().zip(b) {
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail here
        if !(x <= y) {
            return false;
        }
        if x < y {
            strictly = true;
        }
    }
    strictly
}

/// Indices of the non-dominated points (in input order). Duplicated points are all kept.
/// O(M N^2).
pub fn non_dominated(points: &[Vec<f64>]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| !points.iter().any(|q| dominates(q, &points[i])))
        .collect()
}

/// Number of points that dominate each point: Fonseca and Fleming's P_i in thesis eq. 6.2.
pub fn domination_counts(points: &[Vec<f64>]) -> Vec<usize> {
    (0..points.len())
        .map(|i| points.iter().filter(|q| dominates(q, &points[i])).count())
        .collect()
}

/// Fast non-dominated sort (Deb et al. 2002): the fronts as lists of indices, best first;
/// within a front, indices ascend. O(M N^2).
pub fn fast_non_dominated_sort(points: &[Vec<f64>]) -> Vec<Vec<usize>> {
    let n = points.len();
    let mut dominated_by_me: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for i in 0..n {
        for j in (i + 1)..n {
            if dominates(&points[i], &points[j]) {
                dominated_by_me[i].push(j);
                count[j] += 1;
            } else if dominates(&points[j], &points[i]) {
                dominated_by_me[j].push(i);
                count[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominated_by_me[i] {
                count[j] -= 1;
                if count[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// Points that count for a hypervolume: finite and strictly better than `reference` in every
/// objective.
fn inside(points: &[Vec<f64>], reference: &[f64]) -> Vec<Vec<f64>> {
    points
        .iter()
        .filter(|p| p.len() == reference.len() && p.iter().zip(reference).all(|(x, r)| x.is_finite() && x < r))
        .cloned()
        .collect()
}

/// Exact 2-D hypervolume (area dominated by `points` and bounded by `reference`), minimisation.
/// Points not strictly better than the reference in both objectives contribute nothing; dominated
/// points and duplicates are handled. O(N log N).
pub fn hypervolume_2d(points: &[Vec<f64>], reference: [f64; 2]) -> f64 {
    let mut pts: Vec<[f64; 2]> = inside(points, &reference).iter().map(|p| [p[0], p[1]]).collect();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut area = 0.0;
    let mut best_y = reference[1];
    for p in pts {
        if p[1] < best_y {
            area += (reference[0] - p[0]) * (best_y - p[1]);
            best_y = p[1];
        }
    }
    area
}

/// Exact hypervolume in any dimension (recursive slicing along the last objective, the "HSO"
/// scheme; 1-D and 2-D base cases). Cost grows like N^(d-1) log N: fine for the few hundred
/// points of a front in 3-4 objectives, not meant for large d.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let pts = inside(points, reference);
    hv_rec(pts, reference)
}

fn hv_rec(pts: Vec<Vec<f64>>, reference: &[f64]) -> f64 {
    let d = reference.len();
    if pts.is_empty() {
        return 0.0;
    }
    match d {
        0 => 0.0,
        1 => reference[0] - pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => hypervolume_2d(&pts, [reference[0], reference[1]]),
        _ => {
            // Sort by the last objective; slab between consecutive last-objective values is
            // dominated by the (d-1)-D projection of all points with smaller last objective.
            let mut pts = pts;
            pts.sort_by(|a, b| a[d - 1].total_cmp(&b[d - 1]));
            let mut vol = 0.0;
            let mut proj: Vec<Vec<f64>> = Vec::new();
            for k in 0..pts.len() {
                proj.push(pts[k][..d - 1].to_vec());
                let upper = if k + 1 < pts.len() { pts[k + 1][d - 1] } else { reference[d - 1] };
                let depth = upper - pts[k][d - 1];
                if depth > 0.0 {
                    let nd: Vec<Vec<f64>> = non_dominated(&proj).into_iter().map(|i| proj[i].clone()).collect();
                    proj = nd;
                    vol += depth * hv_rec(proj.clone(), &reference[..d - 1]);
                }
            }
            vol
        }
    }
}

/// The compromise-choice rule used for the "chosen solution" of MOGA and NSGA-II runs.
///
/// The thesis (6.3.2.1.1) picks one point of its front by judgement ("to obtain smooth cadence and
/// keep the error in cadence as minimum as possible, with acceptable cycling efficiency") and
/// states no rule, so this library uses the usual one: normalise every objective to [0, 1] over the
/// given set (min -> 0, max -> 1; an objective constant over the set contributes 0), and choose the
/// point nearest (Euclidean) to the ideal point (0, ..., 0). Optional `weights` scale the normalised
/// objectives (e.g. `[2, 1]` to favour objective 0). Non-finite points are never chosen; ties go to
/// the lowest index. Returns an index into `points`, or `None` if no point is finite.
pub fn closest_to_ideal(points: &[Vec<f64>], weights: Option<&[f64]>) -> Option<usize> {
    let finite: Vec<usize> = (0..points.len()).filter(|&i| points[i].iter().all(|x| x.is_finite())).collect();
    let first = *finite.first()?;
    let m = points[first].len();
    let mut lo = vec![f64::INFINITY; m];
    let mut hi = vec![f64::NEG_INFINITY; m];
    for &i in &finite {
        for j in 0..m {
            lo[j] = lo[j].min(points[i][j]);
            hi[j] = hi[j].max(points[i][j]);
        }
    }
    let mut best = None;
    let mut best_d = f64::INFINITY;
    for &i in &finite {
        let mut d2 = 0.0;
        for j in 0..m {
            let range = hi[j] - lo[j];
            let t = if range > 0.0 { (points[i][j] - lo[j]) / range } else { 0.0 };
            let w = weights.and_then(|w| w.get(j).copied()).unwrap_or(1.0);
            d2 += (w * t) * (w * t);
        }
        if d2 < best_d {
            best_d = d2;
            best = Some(i);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(p: &[[f64; 2]]) -> Vec<Vec<f64>> {
        p.iter().map(|x| x.to_vec()).collect()
    }

    #[test]
    fn dominance_basics() {
        assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 3.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 3.0], &[2.0, 2.0]));
        assert!(dominates(&[5.0, 5.0], &[f64::INFINITY, f64::INFINITY]));
        assert!(!dominates(&[f64::INFINITY; 2], &[f64::INFINITY; 2]));
    }

    #[test]
    fn non_dominated_filter_and_sort() {
        let p = v(&[[1.0, 5.0], [2.0, 3.0], [3.0, 4.0], [4.0, 1.0], [5.0, 5.0], [2.0, 3.0]]);
        assert_eq!(non_dominated(&p), vec![0, 1, 3, 5]);
        let fronts = fast_non_dominated_sort(&p);
        assert_eq!(fronts, vec![vec![0, 1, 3, 5], vec![2], vec![4]]);
    }

    #[test]
    fn hypervolume_2d_hand_example() {
        // (1,3), (2,2), (3,1) against (4,4): 3*1 + 2*1 + 1*1 ... staircase = 1*3 + 1*2 + 1*1 = 6
        let p = v(&[[1.0, 3.0], [2.0, 2.0], [3.0, 1.0], [3.5, 3.5], [5.0, 0.0]]);
        assert!((hypervolume_2d(&p, [4.0, 4.0]) - 6.0).abs() < 1e-12);
        assert!((hypervolume(&p, &[4.0, 4.0]) - 6.0).abs() < 1e-12);
        assert_eq!(hypervolume_2d(&[], [1.0, 1.0]), 0.0);
    }

    #[test]
    fn hypervolume_3d_matches_inclusion_exclusion() {
        // Two boxes: a = (1,2,3), b = (2,1,2) vs r = (4,4,4).
        // |A| = 3*2*1 = 6, |B| = 2*3*2 = 12, |A∩B| = (4-2)(4-2)(4-3) = 4 -> 14
        let p = vec![vec![1.0, 2.0, 3.0], vec![2.0, 1.0, 2.0], vec![3.0, 3.0, 3.0]];
        assert!((hypervolume(&p, &[4.0, 4.0, 4.0]) - 14.0).abs() < 1e-12);
        // one point: a plain box
        assert!((hypervolume(&[vec![0.0, 0.0, 0.0, 0.0]], &[1.0, 2.0, 3.0, 4.0]) - 24.0).abs() < 1e-12);
    }

    #[test]
    fn hypervolume_3d_monte_carlo_cross_check() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let pts: Vec<Vec<f64>> = (0..12).map(|_| (0..3).map(|_| rng.random::<f64>()).collect()).collect();
        let r = [1.0, 1.0, 1.0];
        let exact = hypervolume(&pts, &r);
        let n = 200_000;
        let hits = (0..n)
            .filter(|_| {
                let z: Vec<f64> = (0..3).map(|_| rng.random::<f64>()).collect();
                pts.iter().any(|p| p.iter().zip(&z).all(|(a, b)| a <= b))
            })
            .count();
        let mc = hits as f64 / n as f64;
        assert!((exact - mc).abs() < 0.005, "exact {exact} mc {mc}");
    }

    #[test]
    fn choice_rule() {
        let p = v(&[[0.0, 10.0], [0.4, 0.5], [1.0, 0.0], [f64::INFINITY, f64::INFINITY]]);
        assert_eq!(closest_to_ideal(&p, None), Some(1));
        assert_eq!(closest_to_ideal(&p, Some(&[1.0, 100.0])), Some(2));
        assert_eq!(closest_to_ideal(&[vec![f64::INFINITY]], None), None);
    }
}
