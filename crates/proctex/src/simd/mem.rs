//! Memory for kernel outputs.

/// A zeroed buffer of `len` floats for an output about to be written whole.
///
/// A fresh buffer of many MiB costs more in page faults than a
/// magnification costs in arithmetic (16k faults for a 2048 x 2048 RGBA f32
/// output; on the virtual machine of the benchmarks each took 3-15 us). On
/// Linux, buffers of 4 MiB or more are therefore advised to use transparent
/// huge pages (`madvise(MADV_HUGEPAGE)`, where the system allows it), 512x
/// fewer faults. The advice changes no contents, only the page size.
pub(crate) fn output_buffer(len: usize) -> Vec<f32> {
    let v = vec![0.0f32; len];
    #[cfg(target_os = "linux")]
    if len * std::mem::size_of::<f32>() >= 4 << 20 {
        const PAGE: usize = 4096;
        let start = (v.as_ptr() as usize).next_multiple_of(PAGE);
        let end = (v.as_ptr() as usize + len * std::mem::size_of::<f32>()) / PAGE * PAGE;
        if end > start {
            // SAFETY: the range lies inside `v`'s allocation and is page
            // aligned; MADV_HUGEPAGE only changes how the kernel backs it
            // (contents are kept). A failure (e.g. THP disabled) is harmless.
            unsafe {
                libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
            }
        }
    }
    v
}
