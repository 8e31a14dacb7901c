//! The tree's two passes, for any set of F fields: multipoles upward (M2M
//! from the children; a leaf's from its spheres by the caller's P2M), and
//! local expansions downward (L2L from the parent, M2L from the far
//! boxes). Each box is made by one task and written once after its level,
//! so the result does not depend on the thread count.

use super::expansion::{Indices, M2lScratch, BATCH};
use super::tree::Tree;
use rayon::prelude::*;

/// Multipoles of every box, leaves first: `leaf(id, w, e)` gives a leaf's
/// (`w` and `e` are scratch of one and three coefficients per index).
pub(super) fn upward<const F: usize>(
    tree: &Tree,
    ix: &Indices,
    multipoles: &mut Vec<f64>,
    leaf: impl Fn(usize, &mut [f64], &mut [f64]) -> Vec<f64> + Sync,
) {
    let stride = F * ix.len();
    multipoles.clear();
    multipoles.resize(tree.nodes.len() * stride, 0.0);
    let len = ix.len();
    for level in tree.levels.iter().rev() {
        let done = &*multipoles;
        let made: Vec<Vec<f64>> = level
            .par_iter()
            .map_init(
                || (vec![0.0; len], vec![0.0; 3 * len]),
                |(w, e), &id| {
                    let id = id as usize;
                    if tree.nodes[id].is_leaf() {
                        leaf(id, w, e)
                    } else {
                        m2m_box::<F>(tree, ix, id, done, w)
                    }
                },
            )
            .collect();
        for (&id, m) in level.iter().zip(made) {
            multipoles[id as usize * stride..(id as usize + 1) * stride].copy_from_slice(&m);
        }
    }
}

/// Local expansions of every box, root first: the parent's shifted, plus
/// the far boxes'. Boxes for which `wanted` is false (no target in them)
/// keep zeros.
pub(super) fn downward<const F: usize>(
    tree: &Tree,
    ix: &Indices,
    multipoles: &[f64],
    locals: &mut Vec<f64>,
    wanted: impl Fn(usize) -> bool + Sync,
) {
    let stride = F * ix.len();
    locals.clear();
    locals.resize(tree.nodes.len() * stride, 0.0);
    let len = ix.len();
    for level in &tree.levels {
        let done = &*locals;
        let made: Vec<Option<Vec<f64>>> = level
            .par_iter()
            .map_init(
                || (vec![0.0; len], M2lScratch::default()),
                |(w, scratch), &id| {
                    let id = id as usize;
                    wanted(id).then(|| downward_box::<F>(tree, ix, id, multipoles, done, w, scratch))
                },
            )
            .collect();
        for (&id, l) in level.iter().zip(made) {
            if let Some(l) = l {
                locals[id as usize * stride..(id as usize + 1) * stride].copy_from_slice(&l);
            }
        }
    }
}

/// A box's multipoles from its children's, shifted. Compiled for AVX-512
/// and AVX2 too, with the expansions' loops inlined.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn m2m_box<const F: usize>(tree: &Tree, ix: &Indices, id: usize, multipoles: &[f64], w: &mut [f64]) -> Vec<f64> {
    let stride = F * ix.len();
    let node = &tree.nodes[id];
    let mut m = vec![0.0; stride];
    for &c in &node.children {
        let child = &tree.nodes[c as usize];
        let delta = std::array::from_fn(|d| child.centre[d] - node.centre[d]);
        let cm = &multipoles[c as usize * stride..(c as usize + 1) * stride];
        ix.m2m::<F>(cm, delta, w, &mut m);
    }
    m
}

/// One box's local expansion: its parent's shifted, plus its far boxes'
/// (compiled as [`m2m_box`]).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn downward_box<const F: usize>(
    tree: &Tree,
    ix: &Indices,
    id: usize,
    multipoles: &[f64],
    locals: &[f64],
    w: &mut [f64],
    scratch: &mut M2lScratch<F>,
) -> Vec<f64> {
    let stride = F * ix.len();
    let node = &tree.nodes[id];
    let mut l = vec![0.0; stride];
    if node.parent != u32::MAX {
        let p = node.parent as usize;
        let parent = &tree.nodes[p];
        let delta = std::array::from_fn(|d| node.centre[d] - parent.centre[d]);
        ix.l2l::<F>(&locals[p * stride..(p + 1) * stride], delta, w, &mut l);
    }
    for batch in tree.far[id].chunks(BATCH) {
        let r = std::array::from_fn(|d| {
            let mut lanes = [0.0; BATCH];
            for (lane, &b) in lanes.iter_mut().zip(batch) {
                *lane = node.centre[d] - tree.nodes[b as usize].centre[d];
            }
            lanes
        });
        let source = |k: usize| {
            let b = batch[k] as usize;
            &multipoles[b * stride..(b + 1) * stride]
        };
        ix.m2l_batch::<F>(source, r, batch.len(), scratch);
    }
    if !tree.far[id].is_empty() {
        ix.m2l_finish::<F>(scratch, &mut l);
    }
    l
}
