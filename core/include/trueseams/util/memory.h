#pragma once
// Peak resident memory is what a batch of garments on a cluster is charged for. The
// allocator keeps the pages of freed blocks for reuse; after a stage that let go of much
// (folding's working memory) they only inflate the peak of the stages that follow.

namespace trueseams {

/// Returns the allocator's free pages to the system (glibc: malloc_trim); elsewhere does
/// nothing. Costs a few milliseconds; changes no result.
void releaseFreedMemory();

}  // namespace trueseams
