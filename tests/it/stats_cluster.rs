//! The dendrogram leaf order of average-linkage clustering against R's
//! `hclust(as.dist(1 - r), "average")$order`, from tests/fixtures/cluster.json
//! (written by tests/reference/cluster.R): exact equality of the order.

use crate::common;
use study::stats::cluster::average_linkage_order;

#[test]
fn leaf_order_matches_r_hclust_average() {
    let fx = common::fixture_json("cluster.json");
    let cases = fx["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 4);
    for case in cases {
        let n = case["n"].as_u64().expect("n") as usize;
        let d: Vec<f64> = case["d"].as_array().expect("d").iter().map(|v| v.as_f64().expect("number")).collect();
        let expected: Vec<usize> =
            case["order"].as_array().expect("order").iter().map(|v| v.as_u64().expect("index") as usize - 1).collect();
        assert_eq!(average_linkage_order(&d, n).expect("clusters"), expected, "n = {n}");
    }
}
