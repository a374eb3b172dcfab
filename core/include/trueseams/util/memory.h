#pragma once
// Peak resident memory is what a batch of garments on a cluster is charged for. The
// allocator keeps the pages of freed blocks for reuse; after a stage that let go of much
// (folding's working memory) they only inflate the peak of the stages that follow.

namespace trueseams {

/// Returns the allocator's free pages to the system (glibc: malloc_trim); elsewhere does
/// nothing. Whether any page went back. Costs a few milliseconds; changes no result.
bool releaseFreedMemory();

/// Has the allocator map every block of 1 MiB or more on its own and unmap it when freed
/// (glibc: M_MMAP_THRESHOLD fixed at 1 MiB); elsewhere does nothing. glibc's own threshold
/// rises to 32 MiB at the first such block freed, and from then a stage's large arrays,
/// freed, leave holes in the heap that the next stage's do not fit, so the heap grows
/// past them: on the 5 mm sweatshirt it held 198 MB free at the lift's peak, and peak RSS
/// was 425 MB; mapped, 364 MB (the skirt 404 -> 350 MB), for about twice the page faults
/// (system time 0.46 -> 0.9-1.1 s on the skirt). For a run that does each stage once. Call before
/// the work, in a program's main; a library host keeps its own settings. Changes no result.
void mapLargeBlocks();

/// Has the allocator keep freed blocks of up to 32 MiB in its heap for the next request,
/// instead of handing each back to the system and faulting fresh zeroed pages in for the
/// next (glibc: M_MMAP_THRESHOLD 32 MiB, M_TRIM_THRESHOLD 1 GiB, M_TOP_PAD 64 MiB);
/// elsewhere does nothing. For a process that does the same large work again and again
/// (animation frames: a frame of the skirt faulted in ~65,000 pages, a tenth of its time,
/// most of it system time). The peak is unchanged: a freed block is reused before the heap
/// grows, and releaseFreedMemory still returns what is free. Call before the work (it
/// overrides mapLargeBlocks); a library host (MeshLab) keeps its own settings. Changes no
/// result.
void keepFreedMemoryForReuse();

}  // namespace trueseams
