#pragma once
/// The synthesis phase of owada2008 section 7.2: example particles multiplied into the region.
///
/// V_s holds 0 in the region and -inf elsewhere. Every particle (the examples first) disables
/// the voxels closer to its center than its example's density d (-inf) and adds 1 to the shell
/// d <= r < d + 1 voxel around it. Then, until no voxel can be chosen: pick an example j at
/// random among those that still have a candidate, choose a voxel of the region whose D_f lies
/// within half a voxel of f_j with probability proportional to its V_s value (> 0), place a
/// copy of example j there (its axis at the example's angle to grad D_f, a random spin about
/// it), and stamp it.
///
/// ParticleSynthesizer gives exactly the particles of the literal algorithm
/// (synthesizeParticlesReference, which scans every voxel for each particle), in time
/// proportional to the stamps: each example's candidates are kept in a Fenwick tree of integer
/// weights, in voxel order, updated only where a stamp touches.

#include <cstdint>
#include <vector>

#include "cutaway/model/particles.h"
#include "cutaway/paint/guide_field.h"
#include "cutaway/progress.h"

namespace cutaway::paint {

struct SynthesisOptions {
  std::uint64_t seed = 1;  ///< the same seed gives the same particles
  std::size_t maxParticles = 4'000'000;  ///< synthesis stops after this many new particles
  ProgressFn progress;  ///< called now and then with the share of candidates used up; may cancel
};

/// What one synthesis did.
struct SynthesisStats {
  std::size_t candidates = 0;  ///< voxels that belonged to some example's layer
  std::size_t synthesized = 0;  ///< particles added (the examples not counted)
  bool hitLimit = false;  ///< stopped by maxParticles rather than by running out of voxels
};

/// The problem both synthesizers solve: the lattice, the region's voxels, the analysis and the
/// examples it was made from (same order).
struct SynthesisInput {
  const SynthesisLattice* lattice = nullptr;
  const std::vector<std::uint8_t>* inside = nullptr;
  const GuideAnalysis* analysis = nullptr;
  const std::vector<model::ParticleExample>* examples = nullptr;
};

/// The fast synthesizer; keeps its working memory (candidate tables, trees) between calls.
class ParticleSynthesizer {
 public:
  /// Writes the examples and their copies into `out` (replacing its content). Throws
  /// Error(InvalidArgument) for inconsistent input, Error(Cancelled) when progress says stop
  /// (`out` is then unspecified; the caller's Model is untouched).
  void synthesize(const SynthesisInput& input, const SynthesisOptions& options, model::ParticleSet& out, SynthesisStats* stats = nullptr);

 private:
  std::vector<std::uint32_t> mSlot;          // lattice voxel -> candidate index, or kNone
  std::vector<std::int32_t> mValue;          // V_s of each candidate (kDisabled = -inf)
  std::vector<std::uint32_t> mEntryStart;    // candidate -> its (layer, position) entries
  std::vector<std::uint32_t> mEntryLayer, mEntryPos;
  std::vector<std::vector<std::uint32_t>> mLayerVoxels;  // each layer's candidates, in voxel order
  std::vector<std::vector<std::int64_t>> mTree;          // each layer's Fenwick tree of weights
};

/// One-off fast synthesis.
model::ParticleSet synthesizeParticles(const SynthesisInput& input, const SynthesisOptions& options = {}, SynthesisStats* stats = nullptr);

/// The literal algorithm (a full scan of V_s for each particle): the reference the fast one is
/// tested and benchmarked against. Same particles for the same seed.
model::ParticleSet synthesizeParticlesReference(const SynthesisInput& input, const SynthesisOptions& options = {},
                                                SynthesisStats* stats = nullptr);

}  // namespace cutaway::paint
