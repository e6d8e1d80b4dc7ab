#pragma once
/// The repeat module's Document operation `repeat_paste` (parameters in
/// docs/document-format.md): a region's surface copied along two handles with as many whole
/// repetitions of its repeated part as fit, added as a new region. The repeated part is the
/// operation's stroke (in its camera) over the source, analyzed in the item window; without a
/// stroke the whole source stretches along the path.

namespace cutaway::repeat {

void registerRepeatOperations();

}  // namespace cutaway::repeat
