//! Memory for the bins: fixed slabs of records, carved out of large
//! regions that Linux backs with 2 MiB pages.
//!
//! Why: a tile's records lie in one 4 KiB block per chunk, so with small
//! pages rasterizing a tile walks the page tables once for nearly every run
//! of records it reads, and a page walk is costly in a virtual machine (in
//! `perf`, a sixth of the dragon's rasterization sat on the prefetches of
//! the records). With the bins in 2 MiB pages the dragon's frame on two
//! threads measured 27.9 → 26.4 ms, and its first frame takes a few dozen
//! page faults for the bins instead of thousands.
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

/// Where the slabs come from: regions taken from the system, zeroed, and
/// the slabs given back by dropped [`Slabs`].
#[derive(Default)]
pub(crate) struct SlabPool(Mutex<Pool>);

#[derive(Default)]
struct Pool {
    regions: Vec<Region>,
    /// Slabs handed out of the last region.
    used: usize,
    /// Slabs given back, to hand out again.
    free: Vec<NonNull<SlabMemory>>,
}

// SAFETY: the pool owns its regions' memory, and the pointers into it are
// only handed out, each to one owner at a time, under the mutex.
unsafe impl Send for Pool {}

impl SlabPool {
    /// A slab no one else holds.
    fn take(&self) -> NonNull<SlabMemory> {
        let mut pool = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(slab) = pool.free.pop() {
            return slab;
        }
        if pool.regions.is_empty() || pool.used == REGION_SLABS {
            pool.regions.push(Region::new());
            pool.used = 0;
        }
        let base = pool.regions.last().expect("a region").base;
        // SAFETY: `used < REGION_SLABS`, so the slab lies within the region.
        let slab = unsafe { base.add(pool.used) };
        pool.used += 1;
        slab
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
        // its bytes are zeros or records written since, valid values of
        // both record types (integers and floats).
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

/// Zeroed memory for [`REGION_SLABS`] slabs, aligned to a large page.
struct Region {
    base: NonNull<SlabMemory>,
    /// What was taken from the system, to give back.
    mapping: (NonNull<u8>, usize),
}

impl Region {
    /// On Linux, a private anonymous mapping (zero pages, not touched
    /// yet), asked to be backed by large pages before anything touches it.
    #[cfg(target_os = "linux")]
    fn new() -> Region {
        let len = REGION_BYTES + LARGE_PAGE;
        // SAFETY: a fresh anonymous mapping; no existing memory is named.
        let p = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                len,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        if p == libc::MAP_FAILED {
            std::alloc::handle_alloc_error(std::alloc::Layout::from_size_align(len, LARGE_PAGE).expect("a layout"));
        }
        let start = p.cast::<u8>();
        let base = start.wrapping_add(start.align_offset(LARGE_PAGE));
        // SAFETY: `base..base + REGION_BYTES` lies within the mapping (the
        // alignment takes less than the extra large page). A hint: if it is
        // refused, the region has small pages.
        unsafe { libc::madvise(base.cast(), REGION_BYTES, libc::MADV_HUGEPAGE) };
        Region {
            base: NonNull::new(base.cast()).expect("mapped"),
            mapping: (NonNull::new(start).expect("mapped"), len),
        }
    }

    /// Elsewhere, zeroed memory from the global allocator.
    #[cfg(not(target_os = "linux"))]
    fn new() -> Region {
        let layout = Self::layout();
        // SAFETY: the layout is not zero-sized.
        let p = unsafe { std::alloc::alloc_zeroed(layout) };
        let Some(p) = NonNull::new(p) else { std::alloc::handle_alloc_error(layout) };
        Region { base: p.cast(), mapping: (p, REGION_BYTES) }
    }

    #[cfg(not(target_os = "linux"))]
    fn layout() -> std::alloc::Layout {
        std::alloc::Layout::from_size_align(REGION_BYTES, LARGE_PAGE).expect("a layout")
    }
}

impl Drop for Region {
    fn drop(&mut self) {
        let (p, len) = self.mapping;
        // SAFETY: the mapping (or allocation) is this region's, and no slab
        // of it is held any more: every `Slabs` keeps the pool alive.
        #[cfg(target_os = "linux")]
        unsafe {
            libc::munmap(p.as_ptr().cast(), len)
        };
        #[cfg(not(target_os = "linux"))]
        unsafe {
            let _ = len;
            std::alloc::dealloc(p.as_ptr(), Self::layout())
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Slabs are distinct, zeroed when new, and handed out again once
    /// given back; a pool of several regions.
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
        a.get_mut(0).keys[5] = ShadingKey::new([7, 8, 9], 1, true, [1.0; 3]);
        assert_eq!(a.get(0).keys[5].vertices, [7, 8, 9]);
        drop(a);
        let mut b = Slabs::new(pool.clone());
        b.grow();
        assert!(seen.contains(&(b.get(0) as *const _)), "a slab given back");
        assert_eq!(pool.0.lock().unwrap().regions.len(), 2);
    }
}
