//! The processes of an MPI run (the `mpi` feature, `docs/mpi.md`): which
//! rank this is, its block of rows, and the all-gather that puts the blocks
//! together.
//!
//! Every rank runs the same integrator on the same state; only the pair sum
//! and the contact springs are spread, each rank computing a contiguous
//! block of rows (or pairs) and all of them receiving every block. A row is
//! summed in the same order whoever computes it, so results are bitwise the
//! same for any rank count.
//!
//! Without the feature, or launched without `mpiexec`, there is one rank and
//! everything here is the identity. This is the one place that knows about
//! MPI; the rest of nadare asks [`world`].

use crate::error::{Error, Result};
use std::ops::Range;
use std::sync::OnceLock;

/// This process's place among the ranks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ranks {
    rank: usize,
    size: usize,
}

/// Set once by [`init`]; until then (library use, tests) one rank.
static WORLD: OnceLock<Ranks> = OnceLock::new();

/// The ranks of this process's run.
pub fn world() -> Ranks {
    WORLD.get().copied().unwrap_or(Ranks::SINGLE)
}

/// The contiguous block of `n` items that `rank` of `size` owns: the first
/// `n % size` ranks take one item more, so blocks differ by at most one.
pub fn block(n: usize, size: usize, rank: usize) -> Range<usize> {
    let (base, extra) = (n / size, n % size);
    let start = rank * base + rank.min(extra);
    start..start + base + usize::from(rank < extra)
}

impl Ranks {
    /// A run of one process.
    pub const SINGLE: Ranks = Ranks { rank: 0, size: 1 };

    pub fn rank(self) -> usize {
        self.rank
    }

    pub fn size(self) -> usize {
        self.size
    }

    /// The rank that writes files and prints.
    pub fn is_root(self) -> bool {
        self.rank == 0
    }

    /// This rank's block of `n` rows.
    pub fn block(self, n: usize) -> Range<usize> {
        block(n, self.size, self.rank)
    }

    /// `data` holds `data.len() / width` items of `width` numbers, of which
    /// this rank has filled its [`block`](Self::block); afterwards every
    /// rank holds every block.
    pub fn all_gather(self, data: &mut [f64], width: usize) {
        if self.size > 1 {
            mpi_world::all_gather(self, data, width);
        }
    }

    /// Whether every rank holds the same bits in `data` (a collective: all
    /// ranks must call it). Compares a 64-bit hash of the bits.
    pub fn agree(self, data: &[f64]) -> bool {
        if self.size == 1 {
            return true;
        }
        // FNV-1a over the bit patterns: -0.0 and 0.0, or two NaNs, differ.
        let hash = data.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, x| {
            (h ^ x.to_bits()).wrapping_mul(0x0100_0000_01b3)
        });
        mpi_world::all_equal(hash)
    }

    /// Errors unless every rank holds the same `data` (see [`agree`](Self::agree)).
    pub fn check_agree(self, what: &'static str, data: &[f64]) -> Result<()> {
        if self.agree(data) {
            Ok(())
        } else {
            Err(Error::Diverged { what, ranks: self.size })
        }
    }
}

/// Held by the binary for its whole run: MPI is finalised when it drops.
pub struct Session {
    #[cfg(feature = "mpi")]
    _universe: Option<mpi::environment::Universe>,
}

/// Starts MPI, when nadare is built with it, and records this rank in
/// [`world`]. Launched without `mpiexec`, MPI starts as a single rank.
pub fn init() -> Result<Session> {
    #[cfg(feature = "mpi")]
    {
        use mpi::traits::Communicator;
        // Funneled: rayon's threads never call MPI, only the main thread does.
        let (universe, _) = mpi::initialize_with_threading(mpi::Threading::Funneled)
            .ok_or_else(|| Error::Runtime("MPI was initialised twice".into()))?;
        let world = universe.world();
        let ranks = Ranks {
            rank: usize::try_from(world.rank()).expect("MPI ranks are not negative"),
            size: usize::try_from(world.size()).expect("MPI sizes are positive"),
        };
        WORLD
            .set(ranks)
            .map_err(|_| Error::Runtime("the ranks were recorded twice".into()))?;
        Ok(Session {
            _universe: Some(universe),
        })
    }
    #[cfg(not(feature = "mpi"))]
    Ok(Session {})
}

impl Session {
    /// After an error on this rank: with several ranks, ends them all
    /// (MPI_Abort), since the others may be waiting in a collective this
    /// one will never join; with one, returns and the error exits normally.
    pub fn abort_if_shared(&self) {
        if world().size > 1 {
            mpi_world::abort();
        }
    }
}

#[cfg(feature = "mpi")]
mod mpi_world {
    use super::{block, Ranks};
    use mpi::collective::SystemOperation;
    use mpi::datatype::PartitionMut;
    use mpi::topology::SimpleCommunicator;
    use mpi::traits::{Communicator, CommunicatorCollectives};
    use mpi::Count;

    pub(super) fn all_gather(ranks: Ranks, data: &mut [f64], width: usize) {
        let n = data.len() / width;
        // MPI counts are C ints: 2^31 numbers, hundreds of millions of
        // spheres, far beyond what an O(N^2) pair sum can run.
        let count = |k: usize| Count::try_from(k * width).expect("an MPI count fits a C int");
        let (counts, displs): (Vec<Count>, Vec<Count>) = (0..ranks.size)
            .map(|r| {
                let b = block(n, ranks.size, r);
                (count(b.len()), count(b.start))
            })
            .unzip();
        let own = ranks.block(n);
        let send = data[own.start * width..own.end * width].to_vec();
        let mut recv = PartitionMut::new(data, counts, displs);
        SimpleCommunicator::world().all_gather_varcount_into(&send[..], &mut recv);
    }

    pub(super) fn all_equal(value: u64) -> bool {
        let world = SimpleCommunicator::world();
        let (mut low, mut high) = (0u64, 0u64);
        world.all_reduce_into(&value, &mut low, SystemOperation::min());
        world.all_reduce_into(&value, &mut high, SystemOperation::max());
        low == high
    }

    pub(super) fn abort() {
        SimpleCommunicator::world().abort(1)
    }
}

/// Without MPI there is one rank, and none of this is reached.
#[cfg(not(feature = "mpi"))]
mod mpi_world {
    use super::Ranks;

    pub(super) fn all_gather(_: Ranks, _: &mut [f64], _: usize) {
        unreachable!("one rank without the mpi feature")
    }

    pub(super) fn all_equal(_: u64) -> bool {
        unreachable!("one rank without the mpi feature")
    }

    pub(super) fn abort() {
        unreachable!("one rank without the mpi feature")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocks of every rank tile 0..n in rank order, and differ in
    /// length by at most one.
    #[test]
    fn blocks_tile_the_rows_in_order() {
        for n in [0usize, 1, 2, 3, 7, 8, 31, 32, 1000, 8001] {
            for size in 1..=9 {
                let blocks: Vec<Range<usize>> = (0..size).map(|r| block(n, size, r)).collect();
                let mut next = 0;
                for b in &blocks {
                    assert_eq!(b.start, next, "n {n}, size {size}: {blocks:?}");
                    next = b.end;
                }
                assert_eq!(next, n, "n {n}, size {size}: {blocks:?}");
                let lens = blocks.iter().map(|b| b.len());
                let (lo, hi) = (lens.clone().min().unwrap(), lens.max().unwrap());
                assert!(hi - lo <= 1, "n {n}, size {size}: {blocks:?}");
            }
        }
    }

    /// One rank (no `init`): its block is everything, and the collectives
    /// leave the data alone.
    #[test]
    fn one_rank_is_the_identity() {
        let one = world();
        assert_eq!(one, Ranks::SINGLE);
        assert_eq!(one.block(17), 0..17);
        let mut data = vec![1.5, -0.0, f64::NAN];
        one.all_gather(&mut data, 1);
        assert_eq!(data[..2], [1.5, -0.0]);
        assert!(one.agree(&data));
        assert!(one.check_agree("the test", &data).is_ok());
    }
}
