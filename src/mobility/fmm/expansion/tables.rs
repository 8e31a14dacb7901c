//! The tables the expansion operators read, built once per order: the
//! multi-indices, their places, D's recurrence, the shift (M2M, L2L) terms
//! and the harmonic reduction.

use super::NONE;

fn binomial(n: u8, k: u8) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The multi-indices up to `order`, by degree (only those with m_z = 0
/// when `planar`).
pub(super) fn multi_indices(order: usize, planar: bool) -> Vec<[u8; 3]> {
    let mut list = Vec::new();
    for s in 0..=order {
        for i in (0..=s).rev() {
            for j in (0..=s - i).rev() {
                let k = s - i - j;
                if !planar || k == 0 {
                    list.push([i as u8, j as u8, k as u8]);
                }
            }
        }
    }
    list
}

pub(super) fn signed(m: [u8; 3]) -> [i32; 3] {
    [m[0] as i32, m[1] as i32, m[2] as i32]
}

/// A multi-index's place in the list.
pub(super) struct Lookup {
    order: usize,
    side: usize,
    at: Vec<u32>,
}

impl Lookup {
    pub(super) fn new(list: &[[u8; 3]], order: usize) -> Self {
        let side = order + 1;
        let mut lookup = Lookup {
            order,
            side,
            at: vec![NONE; side * side * side],
        };
        for (idx, &m) in list.iter().enumerate() {
            let k = lookup.key(m);
            lookup.at[k] = idx as u32;
        }
        lookup
    }

    fn key(&self, m: [u8; 3]) -> usize {
        (m[0] as usize * self.side + m[1] as usize) * self.side + m[2] as usize
    }

    /// The place of `m`, or NONE for a negative entry, past the order or
    /// not in the list.
    pub(super) fn find(&self, m: [i32; 3]) -> u32 {
        if m.iter().any(|&c| c < 0) || m.iter().sum::<i32>() as usize > self.order {
            return NONE;
        }
        self.at[self.key([m[0] as u8, m[1] as u8, m[2] as u8])]
    }
}

/// D's recurrence's coefficients of D_{m - e_i} and D_{m - 2 e_i}.
pub(super) fn recurrences(list: &[[u8; 3]]) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let degree = |m: &[u8; 3]| (m[0] + m[1] + m[2]) as f64;
    let rec1 = list
        .iter()
        .map(|m| {
            m.map(|c| {
                if c == 0 {
                    0.0
                } else {
                    (2.0 * degree(m) - 1.0) * c as f64 / degree(m)
                }
            })
        })
        .collect();
    let rec2 = list
        .iter()
        .map(|m| {
            m.map(|c| {
                if c < 2 {
                    0.0
                } else {
                    (degree(m) - 1.0) * (c * (c - 1)) as f64 / degree(m)
                }
            })
        })
        .collect();
    (rec1, rec2)
}

/// M2M's and L2L's terms: (high m, low n, m - n, C(m, n)) for every n <= m.
pub(super) fn shifts(list: &[[u8; 3]], lookup: &Lookup) -> Vec<(u32, u32, u32, f64)> {
    let mut shift = Vec::new();
    for (ni, &n) in list.iter().enumerate() {
        for (ki, &k) in list.iter().enumerate() {
            if (0..3).all(|d| k[d] <= n[d]) {
                let diff = lookup.find(std::array::from_fn(|d| n[d] as i32 - k[d] as i32));
                let c: f64 = (0..3).map(|d| binomial(n[d], k[d])).product();
                shift.push((ni as u32, ki as u32, diff, c));
            }
        }
    }
    shift
}

/// The harmonic reduction's (fold, fill): every index with m_z >= 2 and
/// the two it is made of, highest m_z first and lowest first.
pub(super) fn harmonic(list: &[[u8; 3]], lookup: &Lookup) -> (Vec<(u32, [u32; 2])>, Vec<(u32, [u32; 2])>) {
    // d_z^2 (1/r) = -(d_x^2 + d_y^2)(1/r): an index with m_z >= 2 is
    // two of the same degree with two fewer z, down to m_z <= 1.
    let lowered = |m: [u8; 3]| -> [u32; 2] {
        let mut s = signed(m);
        s[2] -= 2;
        [0, 1].map(|d| {
            let mut t = s;
            t[d] += 2;
            lookup.find(t)
        })
    };
    let by_z = |rev: bool| {
        let mut v: Vec<(u32, [u32; 2])> = (0..list.len())
            .filter(|&i| list[i][2] >= 2)
            .map(|i| (i as u32, lowered(list[i])))
            .collect();
        v.sort_by_key(|&(i, _)| (list[i as usize][2], i));
        if rev {
            v.reverse();
        }
        v
    };
    (by_z(true), by_z(false))
}
