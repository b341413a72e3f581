use std::process::ExitCode;

fn main() -> ExitCode {
    reuse_freed_memory();
    lumina::cli::main()
}

/// A render frees the loader's buffers (the inflated text, the parsed
/// pieces) and then allocates the frame's (the bins, the framebuffer).
/// glibc serves each block over its mmap threshold with fresh pages, and
/// the threshold only grows as such blocks are freed, so the frame's
/// buffers faulted in pages zeroed by the kernel beside freed memory that
/// could have held them. Serving blocks up to 32 MiB (glibc's most) from
/// the heap, where freed blocks are reused: the dragon's 62k page faults
/// become 44–50k and its first frame is drawn ~8 ms sooner, for the same peak
/// memory. (Also keeping the heap's freed top, `M_TRIM_THRESHOLD`: 41k,
/// but 188 MB at the peak against 158.)
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn reuse_freed_memory() {
    // SAFETY: `mallopt` only sets a threshold of glibc's allocator; called
    // first thing, before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn reuse_freed_memory() {}
