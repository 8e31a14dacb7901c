//! The adaptive tree (an octree, or a quadtree for a planar set) over the
//! sphere centres, and the dual-tree traversal that sorts every pair of
//! boxes into far (multipole to local) and near (direct) interactions.

/// A box of the tree. Its spheres are `order[lo..hi]`.
#[derive(Debug, Clone)]
pub struct Node {
    pub centre: [f64; 3],
    pub half: f64,
    pub lo: usize,
    pub hi: usize,
    pub level: usize,
    pub parent: u32,
    pub children: Vec<u32>,
    /// Largest distance of a centre from the box centre, and the largest
    /// radius: a pair of boxes is far only if no two of their spheres can
    /// touch, so the far field's formula holds for every pair it takes.
    pub reach: f64,
    pub max_radius: f64,
}

impl Node {
    pub fn is_leaf(&self) -> bool {
        self.children.is_empty()
    }
}

/// Deeper than this a box is a leaf whatever it holds (coincident centres).
const MAX_LEVEL: usize = 40;

#[derive(Debug, Clone, Default)]
pub struct Tree {
    pub nodes: Vec<Node>,
    /// Sphere indices in tree order: every box's spheres are contiguous.
    pub order: Vec<usize>,
    /// Nodes by level, for the upward and downward passes.
    pub levels: Vec<Vec<u32>>,
    /// Per node: the source boxes it takes multipoles from.
    pub far: Vec<Vec<u32>>,
    /// Per leaf (indexed like `nodes`): the source leaves it sums directly.
    pub near: Vec<Vec<u32>>,
}

impl Tree {
    /// Builds the tree over `x` (three coordinates per sphere; `planar`: all
    /// z are 0 and boxes split in x and y only), leaves of at most `leaf`
    /// spheres, and the interaction lists for opening angle `theta`; far
    /// boxes whose spheres make at most `direct_below` pairs are summed
    /// directly, where that is cheaper than an expansion.
    pub fn build(x: &[[f64; 3]], radius: &[f64], planar: bool, leaf: usize, theta: f64, direct_below: f64) -> Tree {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in x {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let mut centre: [f64; 3] = std::array::from_fn(|d| 0.5 * (lo[d] + hi[d]));
        let mut half = (0..3).map(|d| 0.5 * (hi[d] - lo[d])).fold(0.0, f64::max);
        if planar {
            centre[2] = 0.0;
        }
        // Room so that no centre sits on the outer face.
        half = half * (1.0 + 1e-12) + f64::MIN_POSITIVE;
        Tree::build_in(centre, half, x, radius, planar, leaf, theta, direct_below)
    }

    /// As [`Tree::build`], in the root box of `centre` and half-width
    /// `half`, which must hold every point.
    #[allow(clippy::too_many_arguments)]
    pub fn build_in(
        centre: [f64; 3],
        half: f64,
        x: &[[f64; 3]],
        radius: &[f64],
        planar: bool,
        leaf: usize,
        theta: f64,
        direct_below: f64,
    ) -> Tree {
        let n = x.len();
        let mut tree = Tree {
            order: (0..n).collect(),
            ..Tree::default()
        };
        tree.nodes.push(Node {
            centre,
            half,
            lo: 0,
            hi: n,
            level: 0,
            parent: u32::MAX,
            children: Vec::new(),
            reach: 0.0,
            max_radius: 0.0,
        });
        let split_dims = if planar { 2 } else { 3 };
        let mut stack = vec![0usize];
        while let Some(id) = stack.pop() {
            let node = tree.nodes[id].clone();
            if node.hi - node.lo <= leaf || node.level >= MAX_LEVEL {
                continue;
            }
            // Sort the box's spheres by child (a stable counting sort, so
            // the order does not depend on anything but the positions).
            let octant = |i: usize| -> usize {
                (0..split_dims)
                    .map(|d| ((x[i][d] >= node.centre[d]) as usize) << d)
                    .sum()
            };
            let slice = &mut tree.order[node.lo..node.hi];
            let mut buckets: Vec<Vec<usize>> = vec![Vec::new(); 1 << split_dims];
            for &i in slice.iter() {
                buckets[octant(i)].push(i);
            }
            let mut at = node.lo;
            let mut kids = Vec::new();
            for (c, bucket) in buckets.iter().enumerate() {
                if bucket.is_empty() {
                    continue;
                }
                tree.order[at..at + bucket.len()].copy_from_slice(bucket);
                let h = 0.5 * node.half;
                let mut cc = node.centre;
                for (d, v) in cc.iter_mut().enumerate().take(split_dims) {
                    *v += if (c >> d) & 1 == 1 { h } else { -h };
                }
                kids.push(tree.nodes.len() as u32);
                tree.nodes.push(Node {
                    centre: cc,
                    half: h,
                    lo: at,
                    hi: at + bucket.len(),
                    level: node.level + 1,
                    parent: id as u32,
                    children: Vec::new(),
                    reach: 0.0,
                    max_radius: 0.0,
                });
                stack.push(tree.nodes.len() - 1);
                at += bucket.len();
            }
            tree.nodes[id].children = kids;
        }
        for node in &mut tree.nodes {
            for &i in &tree.order[node.lo..node.hi] {
                let r2: f64 = (0..3).map(|d| (x[i][d] - node.centre[d]).powi(2)).sum();
                node.reach = node.reach.max(r2.sqrt());
                node.max_radius = node.max_radius.max(radius[i]);
            }
        }
        let depth = tree.nodes.iter().map(|b| b.level).max().unwrap_or(0);
        tree.levels = vec![Vec::new(); depth + 1];
        for (id, b) in tree.nodes.iter().enumerate() {
            tree.levels[b.level].push(id as u32);
        }
        tree.far = vec![Vec::new(); tree.nodes.len()];
        tree.near = vec![Vec::new(); tree.nodes.len()];
        tree.traverse(0, 0, theta, direct_below);
        tree
    }

    /// Adds source box b to the near list of every leaf under a.
    fn near_under(&mut self, a: usize, b: usize) {
        if self.nodes[a].is_leaf() {
            self.near[a].push(b as u32);
        } else {
            for c in self.nodes[a].children.clone() {
                self.near_under(c as usize, b);
            }
        }
    }

    /// Whether boxes a and b are far for opening angle theta.
    fn far_apart(&self, a: usize, b: usize, theta: f64) -> bool {
        let (p, q) = (&self.nodes[a], &self.nodes[b]);
        let d2: f64 = (0..3).map(|k| (p.centre[k] - q.centre[k]).powi(2)).sum();
        let d = d2.sqrt();
        let spread = p.reach + q.reach;
        spread <= theta * d && d - spread > p.max_radius + q.max_radius
    }

    /// Sorts the pair (target a, source b): far, both leaves (near), or
    /// opens the larger box (a leaf is never opened).
    fn traverse(&mut self, a: usize, b: usize, theta: f64, direct_below: f64) {
        if self.far_apart(a, b, theta) {
            let (p, q) = (&self.nodes[a], &self.nodes[b]);
            if ((p.hi - p.lo) * (q.hi - q.lo)) as f64 <= direct_below {
                self.near_under(a, b);
            } else {
                self.far[a].push(b as u32);
            }
            return;
        }
        let (la, lb) = (self.nodes[a].is_leaf(), self.nodes[b].is_leaf());
        if la && lb {
            self.near[a].push(b as u32);
            return;
        }
        if lb || (!la && self.nodes[a].half >= self.nodes[b].half) {
            for c in self.nodes[a].children.clone() {
                self.traverse(c as usize, b, theta, direct_below);
            }
        } else {
            for c in self.nodes[b].children.clone() {
                self.traverse(a, c as usize, theta, direct_below);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every ordered pair of spheres (i != j) is counted once: directly, or
    /// through exactly one far pair of boxes holding i's and j's.
    #[test]
    fn every_pair_is_taken_once() {
        for planar in [false, true] {
            let n = 300;
            let x: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let s = i as f64;
                    let z = if planar { 0.0 } else { (s * 0.37).sin() * 3.0 };
                    [(s * 0.731).sin() * 10.0 + s * 0.01, (s * 1.37).cos() * 6.0, z]
                })
                .collect();
            let radius = vec![0.05; n];
            // Some far pairs by expansion, some directly.
            let tree = Tree::build(&x, &radius, planar, 8, 0.5, 30.0);
            let mut owner = vec![0usize; n];
            for (id, b) in tree.nodes.iter().enumerate() {
                if b.is_leaf() {
                    for &i in &tree.order[b.lo..b.hi] {
                        owner[i] = id;
                    }
                }
            }
            let ancestors = |mut id: usize| {
                let mut v = vec![id];
                while tree.nodes[id].parent != u32::MAX {
                    id = tree.nodes[id].parent as usize;
                    v.push(id);
                }
                v
            };
            let mut count = vec![0u32; n * n];
            for (a, list) in tree.far.iter().enumerate() {
                for &b in list {
                    let nb = &tree.nodes[b as usize];
                    for i in 0..n {
                        if ancestors(owner[i]).contains(&a) {
                            for &j in &tree.order[nb.lo..nb.hi] {
                                count[i * n + j] += 1;
                            }
                        }
                    }
                }
            }
            for (a, list) in tree.near.iter().enumerate() {
                let na = &tree.nodes[a];
                for &b in list {
                    let nb = &tree.nodes[b as usize];
                    for &i in &tree.order[na.lo..na.hi] {
                        for &j in &tree.order[nb.lo..nb.hi] {
                            count[i * n + j] += 1;
                        }
                    }
                }
            }
            for i in 0..n {
                for j in 0..n {
                    // The self pair comes only from a leaf's near list with itself.
                    assert_eq!(count[i * n + j], 1, "planar {planar}: pair ({i}, {j})");
                }
            }
            assert!(tree.far.iter().any(|l| !l.is_empty()), "no far pairs at all");
            let direct_far = tree
                .near
                .iter()
                .enumerate()
                .any(|(a, l)| l.iter().any(|&b| tree.far_apart(a, b as usize, 0.5)));
            assert!(direct_far, "no far pair summed directly");
        }
    }
}
