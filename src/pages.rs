//! How the system backs the fast path's large buffers with pages: fresh
//! memory faulted in ahead of its first writes, and memory used again moved
//! into large pages. Both are hints, on Linux only: where one is refused (an
//! older kernel, another system), memory behaves as before.

/// Asks the system to back the pages under `len` bytes from `start` now, in
/// one call, as if each were written (`MADV_POPULATE_WRITE`, Linux 5.14 and
/// later). It reads and writes no byte of them.
///
/// Why: one page fault at a time, with two workers faulting in the same
/// page tables, is costly in a virtual machine. Populating each fresh slab
/// of the bins before zeroing it took the dragon's one-frame setup and
/// binning from 28.2–29.6 ms to 24.0–25.1 ms (two threads, eight runs).
pub(crate) fn populate(start: *mut u8, len: usize) {
    #[cfg(target_os = "linux")]
    {
        // SAFETY: `sysconf` only reads a value; `madvise` with this advice
        // changes how the pages are backed, never what they hold (a range
        // that is not mapped writable makes it fail, harmlessly). The start
        // is rounded down to its page, as `madvise` requires: that page
        // holds the range's first byte, so it is mapped.
        unsafe {
            let page = libc::sysconf(libc::_SC_PAGESIZE).max(1) as usize;
            let first = start as usize & !(page - 1);
            let len = len + (start as usize - first);
            libc::madvise(first as *mut libc::c_void, len, libc::MADV_POPULATE_WRITE);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (start, len);
}

/// Asks the system to move `len` bytes from `start`, a multiple of 2 MiB
/// aligned to one, into 2 MiB pages now (`MADV_HUGEPAGE` and
/// `MADV_COLLAPSE`, Linux 6.1 and later). What the memory holds stays.
pub(crate) fn make_large(start: *mut u8, len: usize) {
    #[cfg(target_os = "linux")]
    {
        /// `MADV_COLLAPSE` (the same on every architecture; the `libc`
        /// crate names it for glibc only).
        const MADV_COLLAPSE: libc::c_int = 25;
        // SAFETY: both calls only change how the range's pages are backed,
        // not what they hold.
        unsafe {
            libc::madvise(start.cast(), len, libc::MADV_HUGEPAGE);
            libc::madvise(start.cast(), len, MADV_COLLAPSE);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (start, len);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Neither hint changes what memory holds, at any alignment.
    #[test]
    fn hints_keep_the_contents() {
        let mut v: Vec<u8> = (0..3 << 20).map(|i| (i * 7 + i / 4093) as u8).collect();
        let want = v.clone();
        populate(v[5..].as_mut_ptr(), v.len() - 5);
        populate(v.as_mut_ptr(), 1);
        assert_eq!(v, want);
        let mut big = vec![0u8; 6 << 20];
        let offset = big.as_ptr().align_offset(2 << 20);
        big[offset..offset + (2 << 20)].iter_mut().enumerate().for_each(|(i, b)| *b = (i % 251) as u8);
        let want = big.clone();
        make_large(big[offset..].as_mut_ptr(), 2 << 20);
        assert_eq!(big, want);
    }
}
