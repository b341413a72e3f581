//! Memory for the bins: fixed slabs of records, carved out of large
//! regions that Linux moves into 2 MiB pages once a second frame reuses
//! them.
//!
//! Why: a tile's records lie in one 4 KiB block per chunk, so with small
//! pages rasterizing a tile walks the page tables once for nearly every run
//! of records it reads, and a page walk is costly in a virtual machine (in
//! `perf`, a sixth of the dragon's rasterization sat on the prefetches of
//! the records). With the bins in 2 MiB pages from the second frame on,
//! the dragon's frame on two threads measured 26.7 → 25.7 ms. The first
//! frame keeps small pages (see [`SlabPool::settle`]).
//!
//! A [`SlabPool`] hands each slab to one chunk's [`Slabs`], which gives
//! them back when dropped; the slabs keep the pool (and so their memory)
//! alive.

use super::triangle::{RasterTriangle, ShadingKey};
use std::ptr::NonNull;
use std::sync::{Arc, Mutex, PoisonError};

/// Records per slab.
pub(super) const SLAB: usize = 1024;

/// A slab: [`SLAB`] raster records and their shading keys (64 KiB and
/// 32 KiB).
#[repr(C)]
pub(super) struct SlabMemory {
    pub raster: [RasterTriangle; SLAB],
    pub keys: [ShadingKey; SLAB],
}

/// Slabs per region: 12 MiB, six 2 MiB pages.
const REGION_SLABS: usize = 128;

/// A region's bytes.
const REGION_BYTES: usize = REGION_SLABS * size_of::<SlabMemory>();

/// The size of a large page.
const LARGE_PAGE: usize = 2 << 20;

const _: () = assert!(REGION_BYTES % LARGE_PAGE == 0, "whole large pages");

/// Where the slabs come from: regions from the global allocator, and the
/// slabs given back by dropped [`Slabs`].
#[derive(Default)]
pub(crate) struct SlabPool(Mutex<Pool>);

#[derive(Default)]
struct Pool {
    regions: Vec<Region>,
    /// Per worker, the region it takes fresh slabs from and how many it has
    /// taken: each worker faults in pages of its own region, so that the
    /// workers do not wait on each other's page-table locks (in the first
    /// frame, a third of the setup was spent backing fresh pages).
    current: Vec<Option<(usize, usize)>>,
    /// Slabs given back, to hand out again (holding old records).
    free: Vec<NonNull<SlabMemory>>,
}

// SAFETY: the pool owns its regions' memory, and the pointers into it are
// only handed out, each to one owner at a time, under the mutex.
unsafe impl Send for Pool {}

impl SlabPool {
    /// A slab no one else holds.
    fn take(&self) -> NonNull<SlabMemory> {
        let fresh = {
            let mut pool = self.0.lock().unwrap_or_else(PoisonError::into_inner);
            if let Some(slab) = pool.free.pop() {
                return slab;
            }
            let worker = rayon::current_thread_index().unwrap_or(0);
            if pool.current.len() <= worker {
                pool.current.resize(worker + 1, None);
            }
            let (region, used) = match pool.current[worker] {
                Some((region, used)) if used < REGION_SLABS => (region, used),
                _ => {
                    pool.regions.push(Region::new());
                    (pool.regions.len() - 1, 0)
                }
            };
            pool.current[worker] = Some((region, used + 1));
            // SAFETY: `used < REGION_SLABS`: the slab lies within the region.
            unsafe { pool.regions[region].base.add(used) }
        };
        // Faulted in and zeroed outside the lock (the other workers take
        // slabs meanwhile): no one else holds it, and zeroed it holds valid
        // records. Its pages are asked for first in one call (see
        // `pages::populate`): faulted in by the zeroing one at a time, the
        // dragon's first frame took ~4 ms longer to bin.
        crate::pages::populate(fresh.as_ptr().cast(), size_of::<SlabMemory>());
        // SAFETY: the slab is within a live region and ours alone.
        unsafe { fresh.write_bytes(0, 1) };
        fresh
    }

    /// Moves the regions a frame has already used into large pages: called
    /// before binning each frame, so that a one-frame render never waits on
    /// them (fresh large pages measured 20 to 200 ms for the dragon's first
    /// frame, from one run to the next, on this project's virtual machine),
    /// and later frames read their records without page walks.
    pub fn settle(&self) {
        let mut pool = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        for region in pool.regions.iter_mut().filter(|r| !r.large) {
            region.make_large();
        }
    }

    fn give_back(&self, slabs: &mut Vec<NonNull<SlabMemory>>) {
        self.0.lock().unwrap_or_else(PoisonError::into_inner).free.append(slabs);
    }
}

/// One chunk's slabs, which it keeps from frame to frame (fresh pages cost
/// more than the records written into them).
pub(super) struct Slabs {
    pool: Arc<SlabPool>,
    taken: Vec<NonNull<SlabMemory>>,
}

// SAFETY: each slab is this value's alone (the pool hands it out once
// until it is given back on drop), read through `&self` and written
// through `&mut self`; the `Arc` keeps its memory alive.
unsafe impl Send for Slabs {}
// SAFETY: as above.
unsafe impl Sync for Slabs {}

impl Default for Slabs {
    /// Slabs from a pool of their own.
    fn default() -> Self {
        Slabs::new(Arc::default())
    }
}

impl Slabs {
    pub fn new(pool: Arc<SlabPool>) -> Slabs {
        Slabs { pool, taken: Vec::new() }
    }

    pub fn len(&self) -> usize {
        self.taken.len()
    }

    /// Takes one more slab from the pool.
    pub fn grow(&mut self) {
        self.taken.push(self.pool.take());
    }

    #[inline(always)]
    pub fn get(&self, s: usize) -> &SlabMemory {
        // SAFETY: the slab is ours alone and alive (see `Send for Slabs`);
        // its bytes are zeros or records written since (`take` zeroes a
        // fresh slab), valid values of both record types (integers and
        // floats).
        unsafe { self.taken[s].as_ref() }
    }

    #[inline(always)]
    pub fn get_mut(&mut self, s: usize) -> &mut SlabMemory {
        // SAFETY: as in `get`, and `&mut self` makes this the only access.
        unsafe { self.taken[s].as_mut() }
    }
}

impl Drop for Slabs {
    fn drop(&mut self) {
        self.pool.give_back(&mut self.taken);
    }
}

/// Memory for [`REGION_SLABS`] slabs, aligned to a large page, from the
/// global allocator (so that a one-frame render reuses what loading
/// freed), not initialized: [`SlabPool::take`] zeroes each slab it hands
/// out for the first time.
struct Region {
    base: NonNull<SlabMemory>,
    /// Whether the region has been asked to be backed by large pages.
    large: bool,
}

impl Region {
    fn layout() -> std::alloc::Layout {
        std::alloc::Layout::from_size_align(REGION_BYTES, LARGE_PAGE).expect("a layout")
    }

    fn new() -> Region {
        let layout = Self::layout();
        // SAFETY: the layout is not zero-sized.
        let p = unsafe { std::alloc::alloc(layout) };
        let Some(p) = NonNull::new(p) else { std::alloc::handle_alloc_error(layout) };
        Region { base: p.cast(), large: false }
    }

    /// Moves the region into large pages now (a hint, which may be
    /// refused).
    fn make_large(&mut self) {
        crate::pages::make_large(self.base.as_ptr().cast(), REGION_BYTES);
        self.large = true;
    }
}

impl Drop for Region {
    fn drop(&mut self) {
        // SAFETY: allocated in `new` with this layout, and no slab of it is
        // held any more: every `Slabs` keeps the pool alive.
        unsafe { std::alloc::dealloc(self.base.as_ptr().cast(), Self::layout()) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Slabs are distinct, zeroed when new, keep their records when the
    /// pool settles, and are handed out again once given back; a pool of
    /// several regions.
    #[test]
    fn slabs_are_distinct_and_reused() {
        let pool = Arc::new(SlabPool::default());
        let mut a = Slabs::new(pool.clone());
        for _ in 0..REGION_SLABS + 3 {
            a.grow();
        }
        let mut seen: Vec<*const SlabMemory> = (0..a.len()).map(|s| a.get(s) as *const _).collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), REGION_SLABS + 3, "distinct slabs");
        assert!(a.get(REGION_SLABS + 2).keys.iter().all(|k| k.vertices == [0; 3]), "zeroed");
        a.get_mut(0).keys[5] = ShadingKey::new([7, 8, 9], 1, true, [1.0; 3], 0);
        // Moved into large pages (where the system allows), the records stay.
        pool.settle();
        assert_eq!(a.get(0).keys[5].vertices, [7, 8, 9]);
        assert!(pool.0.lock().unwrap().regions.iter().all(|r| r.large));
        drop(a);
        let mut b = Slabs::new(pool.clone());
        b.grow();
        assert!(seen.contains(&(b.get(0) as *const _)), "a slab given back");
        assert_eq!(pool.0.lock().unwrap().regions.len(), 2);
    }

    /// Workers taking slabs at once get distinct ones, each from regions
    /// of its own.
    #[test]
    fn workers_take_from_regions_of_their_own() {
        let pool = Arc::new(SlabPool::default());
        let workers = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let held: Vec<Slabs> = workers.broadcast(|_| {
            let mut slabs = Slabs::new(pool.clone());
            for _ in 0..REGION_SLABS + 5 {
                slabs.grow();
            }
            slabs
        });
        let taken: Vec<Vec<usize>> = held
            .iter()
            .map(|slabs| (0..slabs.len()).map(|s| slabs.get(s) as *const SlabMemory as usize).collect())
            .collect();
        let regions: Vec<usize> = pool.0.lock().unwrap().regions.iter().map(|r| r.base.as_ptr() as usize).collect();
        assert_eq!(regions.len(), 4, "two regions per worker");
        let region_of = |a: usize| regions.iter().position(|&r| (r..r + REGION_BYTES).contains(&a)).unwrap();
        let mut all: Vec<usize> = taken.iter().flatten().copied().collect();
        all.sort();
        all.dedup();
        assert_eq!(all.len(), 2 * (REGION_SLABS + 5), "distinct slabs");
        let mine = |w: usize| taken[w].iter().map(|&a| region_of(a)).collect::<std::collections::BTreeSet<_>>();
        assert!(mine(0).is_disjoint(&mine(1)), "{:?} {:?}", mine(0), mine(1));
    }
}
