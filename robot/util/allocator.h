#pragma once
// Process-wide tuning of glibc's allocator for programs that allocate and free large buffers at a
// high rate (LibTorch tensors of tens of megabytes in training and learned-feature extraction).

namespace vtrb {

/// Keeps freed memory in the process instead of returning it to the kernel: large blocks come
/// from the main heap rather than from fresh mmap() regions, and that heap is never trimmed. (In
/// other threads' arenas, blocks over 64 MB and wholly free sub-heaps still go back to the kernel;
/// LibTorch allocates its tensors on the calling thread, here the main one.) Without it,
/// every large tensor is a new mapping whose pages fault in again on first touch, which cost 3x in
/// training steps and 2-3x in learned-feature extraction on this project's 2-core machine. The
/// price is that the resident size stays at its peak. Call once, early in main().
void RetainFreedMemory();

}  // namespace vtrb
