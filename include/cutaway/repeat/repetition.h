#pragma once
/// Finding the repetition in a depth image (copy-paste paper, section 3.3 and Figure 8): each
/// raster of the depth buffer along the user's stroke is correlated with a cosine and a sine
/// of every whole wavelength from 2 pixels to half the stroke's width, the magnitude
/// sqrt(C^2 + S^2) summed over the rasters, and the peak of that spectrum is the wavelength of
/// the repeated elements (refined below a pixel); the part is then split into that many whole
/// elements, cut where the depth is deepest (the gaps between pickets, the grooves between
/// drums), and what is left over goes to the parts beside it.
///
/// Rasters are the depth image's rows (Axis::X) or columns (Axis::Y) over the stroke's pixels;
/// empty pixels take the farthest depth seen in the stroke's rasters, and each raster's mean is
/// removed first (so the background and the object's own offset are not a wavelength).

#include <vector>

#include "cutaway/repeat/depth_image.h"

namespace cutaway::repeat {

enum class Axis { X, Y };

/// The stroke over the repeated part, in pixels of the depth image (pixel i covers [i, i+1)):
/// along `axis` between `from` and `to` (either order), over the rasters crossing it: rows
/// (axis X) or columns (axis Y) bandFrom to bandTo, inclusive (all of them when bandTo <
/// bandFrom). The samples are the pixels whose centers lie between from and to.
struct RepetitionSpan {
  Axis axis = Axis::X;
  double from = 0, to = 0;
  int bandFrom = 0, bandTo = -1;
};

/// The paper's statistic at every whole wavelength: out[l] for l in [2, w / 2] (w the
/// stroke's samples; out[0] and out[1] are 0). Computed exactly (each raster folded modulo l,
/// then an l-point correlation: the same sums reassociated, about w^2 / 2 additions per raster
/// instead of 2 w^2 multiply-adds), rasters in parallel. Throws Error(InvalidArgument) when the
/// stroke has fewer than 4 samples, lies outside the image, or no raster sees anything.
std::vector<double> repetitionSpectrum(const DepthImage& image, const RepetitionSpan& span);

/// The same by the literal sums, sum over rasters of |sum_x z(x) e^(-2 pi i x / l)| (tests).
std::vector<double> repetitionSpectrumReference(const DepthImage& image, const RepetitionSpan& span);

/// The statistic at any wavelength l > 0 (pixels, not only whole ones), by the literal sums.
double repetitionStatistic(const DepthImage& image, const RepetitionSpan& span, double wavelength);

struct RepetitionOptions {
  /// The peak must be at least this many times the spectrum's mean, else there is no
  /// repetition; > 1.
  double minProminence = 2.0;
  /// The part one wavelength along must match itself at least this well (the rasters'
  /// correlation with themselves shifted by the wavelength), else there is no repetition (a
  /// smooth part's spectrum has peaks too); in (-1, 1).
  double minCorrelation = 0.5;
  /// A longer wavelength whose own peak reaches this fraction of the highest is taken instead
  /// (narrow pickets give harmonics at l/2, l/3 as strong as the fundamental); in (0, 1].
  double harmonicFraction = 0.7;
  /// Refine the wavelength below a pixel: the spectrum's peak is biased when the stroke holds
  /// few elements (5% at 2.5), so the period is where the rasters best match themselves shifted
  /// (least mean squared difference), searched within 12% of the peak to 1e-3 pixel.
  bool refine = true;
};

struct Repetition {
  double wavelength = 0;  ///< pixels
  /// Where the elements are cut, pixels along the axis, ascending: elements + 1 positions,
  /// `wavelength` apart, at the depth maxima of the fundamental. The elements are those whose
  /// centers lie on the stroke.
  std::vector<double> boundaries;
  int elements = 0;
  double prominence = 0;          ///< the peak over the spectrum's mean
  double correlation = 0;         ///< of the rasters with themselves one wavelength along
  std::vector<double> spectrum;   ///< repetitionSpectrum()
};

/// Finds the repetition along `span`. Throws Error(InvalidArgument) as repetitionSpectrum(),
/// and when no repetition is found: the strongest wavelength is the longest tried (the stroke
/// covers fewer than 2 elements, or the part is not periodic), the peak is not prominent
/// enough, the part does not match itself one wavelength along, or fewer than 2 elements'
/// centers lie on the stroke. The message says which.
Repetition analyzeRepetition(const DepthImage& image, const RepetitionSpan& span, const RepetitionOptions& options = {});

}  // namespace cutaway::repeat
