#pragma once
/// The repeat module's Document operations `repeat_paste` and `repeat_straighten` (parameters in
/// docs/document-format.md): a region's surface copied along two handles with as many whole
/// repetitions of its repeated part as fit, added as a new region. The repeated part is the
/// operation's stroke (in its camera) over the source, analyzed in the item window; without a
/// stroke the whole source stretches along the path. `repeat_straighten` straightens a region's
/// surface in place along the operation's one stroke (its central axis, in its camera; see
/// straighten.h), as the paper's optional deformation of a loaded source (Figure 2).

namespace cutaway::repeat {

void registerRepeatOperations();

}  // namespace cutaway::repeat
