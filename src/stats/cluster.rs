//! Agglomerative hierarchical clustering with average linkage (UPGMA) and
//! the leaf order of its dendrogram, as R's `hclust(d, method = "average")`
//! returns it in `$order`.
//!
//! Average linkage (Sokal & Michener 1958): start with every item its own
//! cluster; repeatedly merge the two clusters A, B at the smallest distance
//! and set the distance of the merged cluster to every other cluster C to
//! the size-weighted mean d(A∪B, C) = (|A| d(A, C) + |B| d(B, C)) / (|A| + |B|)
//! (Lance & Williams 1967), which is the mean of the item-to-item distances.
//!
//! The leaf order follows R's conventions for its merge matrix: in each merge
//! a singleton comes before a cluster, two singletons in index order, two
//! clusters in the order they were formed; the order lists the leaves of the
//! final merge depth first, left before right. Of equal smallest distances the
//! pair found first scanning i < j in index order is merged (R's Fortran scans
//! the same way; with ties the two may still differ).

use super::{StatsError, StatsResult};

/// The dendrogram leaf order (0-based indices) of average-linkage clustering
/// of `n` items with the symmetric distance matrix `d` (row-major n × n; the
/// diagonal is ignored).
///
/// # Errors
/// [`StatsError::LengthMismatch`] when `d` is not n × n,
/// [`StatsError::NonFinite`] for a NaN or infinite off-diagonal distance.
///
/// # Example
/// R: `hclust(dist(c(0, 1, 5, 6.5, 20)), "average")$order` is 5 1 2 3 4: the
/// point at 20 joins the other four last, and a singleton is listed first.
/// ```
/// use study::stats::cluster::average_linkage_order;
/// let x = [0.0f64, 1.0, 5.0, 6.5, 20.0];
/// let d: Vec<f64> = x.iter().flat_map(|a| x.iter().map(move |b| (a - b).abs())).collect();
/// assert_eq!(average_linkage_order(&d, 5).unwrap(), vec![4, 0, 1, 2, 3]);
/// ```
pub fn average_linkage_order(d: &[f64], n: usize) -> StatsResult<Vec<usize>> {
    if d.len() != n * n {
        return Err(StatsError::LengthMismatch { what: "distance matrix".into(), a: n * n, b: d.len() });
    }
    if let Some(index) = d.iter().enumerate().position(|(k, v)| k / n != k % n && !v.is_finite()) {
        return Err(StatsError::NonFinite { what: "distance matrix".into(), index });
    }
    if n <= 1 {
        return Ok((0..n).collect());
    }
    // working distances between active clusters, indexed by a representative
    let mut dist = d.to_vec();
    let mut size = vec![1usize; n];
    let mut active = vec![true; n];
    // node of each active representative: Leaf(i) or Merge(step)
    let mut node: Vec<Node> = (0..n).map(Node::Leaf).collect();
    let mut merges: Vec<(Node, Node)> = Vec::with_capacity(n - 1);
    for _ in 0..n - 1 {
        let (mut bi, mut bj, mut best) = (0, 0, f64::INFINITY);
        for i in 0..n {
            if !active[i] {
                continue;
            }
            for j in i + 1..n {
                if active[j] && dist[i * n + j] < best {
                    (bi, bj, best) = (i, j, dist[i * n + j]);
                }
            }
        }
        let (a, b) = (node[bi], node[bj]);
        merges.push(if a.before(b) { (a, b) } else { (b, a) });
        let (sa, sb) = (size[bi] as f64, size[bj] as f64);
        for k in 0..n {
            if active[k] && k != bi && k != bj {
                let v = (sa * dist[bi * n + k] + sb * dist[bj * n + k]) / (sa + sb);
                dist[bi * n + k] = v;
                dist[k * n + bi] = v;
            }
        }
        size[bi] += size[bj];
        active[bj] = false;
        node[bi] = Node::Merge(merges.len() - 1);
    }
    let mut order = Vec::with_capacity(n);
    let mut stack = vec![Node::Merge(merges.len() - 1)];
    while let Some(top) = stack.pop() {
        match top {
            Node::Leaf(i) => order.push(i),
            Node::Merge(m) => {
                let (left, right) = merges[m];
                stack.push(right);
                stack.push(left);
            }
        }
    }
    Ok(order)
}

/// A dendrogram node: an item or the cluster formed at a merge step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Node {
    Leaf(usize),
    Merge(usize),
}

impl Node {
    /// Whether `self` is listed before `other` in a merge (R's convention).
    fn before(self, other: Node) -> bool {
        match (self, other) {
            (Node::Leaf(a), Node::Leaf(b)) => a < b,
            (Node::Leaf(_), Node::Merge(_)) => true,
            (Node::Merge(_), Node::Leaf(_)) => false,
            (Node::Merge(a), Node::Merge(b)) => a < b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_sizes_and_errors() {
        assert_eq!(average_linkage_order(&[], 0).unwrap(), Vec::<usize>::new());
        assert_eq!(average_linkage_order(&[0.0], 1).unwrap(), vec![0]);
        assert!(average_linkage_order(&[0.0, 1.0, 1.0], 2).is_err());
        assert!(average_linkage_order(&[0.0, f64::NAN, f64::NAN, 0.0], 2).is_err());
    }
}
