//! Big read-mostly arrays (BVH nodes, triangle blocks) on 2 MiB pages where the system
//! offers them (Linux transparent huge pages, `madvise` mode), as Embree allocates its own.
//! Incoherent rays touch their nodes and triangles at random: with 4 KiB pages nearly every
//! access of a 70 MB structure misses the TLB, and the page walk costs another cache miss.

/// Arrays smaller than this stay where they are (they fit the TLB's reach anyway).
const MIN_BYTES: usize = 4 << 20;

/// `v` moved into memory the kernel is asked to back with huge pages (a copy, made before the
/// new memory is touched, so the pages are huge from their first fault); `v` itself when it is
/// small or the system has no such pages.
pub(crate) fn on_huge_pages<T: Copy>(v: Vec<T>) -> Vec<T> {
    let bytes = std::mem::size_of_val(v.as_slice());
    if bytes < MIN_BYTES || !cfg!(target_os = "linux") {
        return v;
    }
    let mut out: Vec<T> = Vec::with_capacity(v.len());
    advise_huge(out.as_mut_ptr().cast(), bytes);
    out.extend_from_slice(&v);
    out
}

/// Asks for the whole 4 KiB pages inside `[ptr, ptr + len)` to be backed by huge pages.
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn advise_huge(ptr: *mut u8, len: usize) {
    const PAGE: usize = 4096;
    let start = (ptr as usize).next_multiple_of(PAGE);
    let end = (ptr as usize + len) & !(PAGE - 1);
    if end > start {
        // SAFETY: `madvise(MADV_HUGEPAGE)` only changes how the kernel backs the pages of a
        // range this process has allocated (a live allocation of at least `len` bytes); it
        // never changes their contents or their validity. It fails harmlessly (ignored) where
        // transparent huge pages are off.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_: *mut u8, _: usize) {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_keeps_every_element() {
        let small: Vec<u32> = (0..1000).collect();
        assert_eq!(on_huge_pages(small.clone()), small);
        let big: Vec<[f32; 4]> = (0..(MIN_BYTES / 16 + 12_345)).map(|i| [i as f32, 1.0, 2.0, -(i as f32)]).collect();
        assert_eq!(on_huge_pages(big.clone()), big);
    }
}
