// The repetition analysis of the copy-paste paper (section 3.3, Figure 8); see repetition.h.

#include "cutaway/repeat/repetition.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <numbers>

#include "cutaway/error.h"
#include "cutaway/parallel.h"

namespace cutaway::repeat {

namespace {

// The kernels below are plain loops that GCC vectorizes; on x86-64 they are also compiled for
// AVX2 and picked at run time (target_clones), since a portable build targets SSE2 only (no
// FMA: fused rounding would make the sums differ between machines).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define CUTAWAY_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CUTAWAY_CLONES
#endif

// The stroke's rasters as rows of `w` mean-free samples (rasters that see nothing dropped).
struct Rasters {
  int w = 0;
  int first = 0;  // pixel index of sample 0 along the axis
  std::vector<double> values;  // rows x w
  std::size_t rows() const { return w ? values.size() / std::size_t(w) : 0; }
  const double* row(std::size_t r) const { return values.data() + r * std::size_t(w); }
};

Rasters gatherRasters(const DepthImage& image, const RepetitionSpan& span) {
  if (image.width < 1 || image.height < 1 || image.depth.size() != std::size_t(image.width) * std::size_t(image.height))
    throw Error(ErrorCode::InvalidArgument, "the depth image is " + std::to_string(image.width) + " x " + std::to_string(image.height) + " but holds " +
                                                std::to_string(image.depth.size()) + " values");
  const bool alongX = span.axis == Axis::X;
  const int length = alongX ? image.width : image.height, across = alongX ? image.height : image.width;
  if (!std::isfinite(span.from) || !std::isfinite(span.to)) throw Error(ErrorCode::InvalidArgument, "the repetition stroke's ends are not finite");
  const double lo = std::min(span.from, span.to), hi = std::max(span.from, span.to);
  const int i0 = std::max(0, int(std::ceil(lo - 0.5))), i1 = std::min(length - 1, int(std::floor(hi - 0.5)));
  Rasters r;
  r.first = i0;
  r.w = i1 - i0 + 1;
  if (r.w < 4)
    throw Error(ErrorCode::InvalidArgument, "the repetition stroke from " + std::to_string(span.from) + " to " + std::to_string(span.to) + " covers " +
                                                std::to_string(std::max(0, r.w)) + " pixels of the " + std::to_string(image.width) + " x " +
                                                std::to_string(image.height) + " image along its axis; it needs at least 4");
  int b0 = 0, b1 = across - 1;
  if (span.bandTo >= span.bandFrom) b0 = std::max(0, span.bandFrom), b1 = std::min(across - 1, span.bandTo);
  auto depth = [&](int along, int band) { return alongX ? image.at(along, band) : image.at(band, along); };
  // Each raster of the band on its own (the same values and sums as one after the other): the
  // farthest depth seen and which rasters see anything, then the seen ones, mean-free.
  const std::size_t bands = std::size_t(b1 - b0 + 1);
  std::vector<float> farthestOf(bands, -DepthImage::kEmpty);
  std::vector<char> seen(bands, 0);
  parallelFor(bands, [&](std::size_t q) {
    for (int i = i0; i <= i1; ++i)
      if (const float d = depth(i, b0 + int(q)); d < DepthImage::kEmpty) farthestOf[q] = std::max(farthestOf[q], d), seen[q] = 1;
  }, 16);
  const float farthest = *std::max_element(farthestOf.begin(), farthestOf.end());
  if (!(farthest > -DepthImage::kEmpty)) throw Error(ErrorCode::InvalidArgument, "nothing is seen under the repetition stroke");
  std::vector<std::size_t> rowOf(bands, 0);  // where each seen raster goes
  std::size_t rows = 0;
  for (std::size_t q = 0; q < bands; ++q)
    if (seen[q]) rowOf[q] = rows++;
  r.values.resize(rows * std::size_t(r.w));
  parallelFor(bands, [&](std::size_t q) {
    if (!seen[q]) return;
    double* row = r.values.data() + rowOf[q] * std::size_t(r.w);
    double mean = 0;
    for (int i = i0; i <= i1; ++i) {
      const float d = depth(i, b0 + int(q));
      row[i - i0] = d < DepthImage::kEmpty ? d : farthest;
      mean += row[i - i0];
    }
    mean /= r.w;
    for (int x = 0; x < r.w; ++x) row[x] -= mean;
  }, 16);
  return r;
}

// The literal correlation of one raster with the wavelength l: sum_x z(x) e^(-2 pi i x / l).
std::complex<double> correlate(const double* z, int w, double l) {
  double c = 0, s = 0;
  for (int x = 0; x < w; ++x) {
    const double a = 2 * std::numbers::pi * x / l;
    c += z[x] * std::cos(a);
    s += z[x] * std::sin(a);
  }
  return {c, -s};
}

// cos and sin of 2 pi p / l for every whole l in [2, w/2] and p < l, packed by l, each l's
// run padded with zeros to a multiple of 8, in single precision. The folds sum mean-free
// samples (with cancellation) in float; each raster's magnitude and the sum over rasters are
// in double. Tested against the literal double sums to 1e-6 relative on random images; the
// peak is then chosen from the spectrum, the wavelength refined in double.
struct RootTables {
  std::vector<std::size_t> offset;  // offset[l]: where wavelength l's p = 0 is
  std::vector<float> cosine, sine;
  explicit RootTables(int maxWavelength) : offset(std::size_t(maxWavelength) + 2, 0) {
    for (int l = 2; l <= maxWavelength; ++l) offset[std::size_t(l) + 1] = offset[std::size_t(l)] + (std::size_t(l) + 7) / 8 * 8;
    cosine.assign(offset.back(), 0.f);
    sine.assign(offset.back(), 0.f);
    parallelFor(std::size_t(maxWavelength) + 1, [&](std::size_t l) {
      if (l < 2) return;
      for (std::size_t p = 0; p < l; ++p) {
        const double a = 2 * std::numbers::pi * double(p) / double(l);
        cosine[offset[l] + p] = float(std::cos(a));
        sine[offset[l] + p] = float(std::sin(a));
      }
    }, 16);
  }
};

// Readable floats a raster of w samples needs for foldedMagnitude() at every l <= w / 2: zeros
// after the samples up to a whole number of periods and one vector more.
int paddedLength(int w) { return w + w / 2 + 8; }

// |sum_x z(x) e^(-2 pi i x / l)|, folded: z summed modulo l (fold[p] = z(p) + z(p + l) + ...,
// in that order), eight bins at a time, each group correlated with l's tables as soon as it is
// complete (no fold stored). z must be readable and zero from w to paddedLength(w); lanes past
// l meet the tables' zeros. Eight interleaved partial sums in a fixed order: the same result
// on every machine and thread count.
CUTAWAY_CLONES double foldedMagnitude(const float* __restrict z, int w, int l, const float* __restrict cs, const float* __restrict sn) {
  typedef float Lanes __attribute__((vector_size(32)));
  const int periods = (w + l - 1) / l;
  Lanes c = {0, 0, 0, 0, 0, 0, 0, 0}, s = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int p = 0; p < l; p += 8) {
    Lanes bin, a, b;
    std::memcpy(&bin, z + p, sizeof bin);
    for (int k = 1; k < periods; ++k) {
      Lanes v;
      std::memcpy(&v, z + std::size_t(k) * std::size_t(l) + std::size_t(p), sizeof v);
      bin += v;
    }
    std::memcpy(&a, cs + p, sizeof a);
    std::memcpy(&b, sn + p, sizeof b);
    c += bin * a;
    s += bin * b;
  }
  double C = 0, S = 0;
  for (int k = 0; k < 8; ++k) C += double(c[k]), S += double(s[k]);
  return std::sqrt(C * C + S * S);
}

// The magnitudes of rasters [first, last) at every whole wavelength, added to `out` raster by
// raster. Wavelength by wavelength over the block, so that l's tables stay in cache while the
// block's rasters pass (the tables of every l together are megabytes).
void blockSpectrum(const Rasters& r, std::size_t first, std::size_t last, const RootTables& roots, std::vector<float>& rows, std::vector<double>& out) {
  const std::size_t stride = std::size_t(paddedLength(r.w));
  rows.assign((last - first) * stride, 0.f);
  for (std::size_t k = first; k < last; ++k)
    std::transform(r.row(k), r.row(k) + r.w, rows.begin() + std::ptrdiff_t((k - first) * stride), [](double v) { return float(v); });
  for (int l = 2; l <= r.w / 2; ++l) {
    const float* cs = roots.cosine.data() + roots.offset[std::size_t(l)];
    const float* sn = roots.sine.data() + roots.offset[std::size_t(l)];
    for (std::size_t k = first; k < last; ++k) out[std::size_t(l)] += foldedMagnitude(rows.data() + (k - first) * stride, r.w, l, cs, sn);
  }
}

// The complex sum over rasters at wavelength l (its argument is the fundamental's phase).
std::complex<double> summedCorrelation(const Rasters& r, double l) {
  // correlate()'s cosines and sines, once for all rasters (the same values, the same sums).
  std::vector<double> cs(std::size_t(r.w)), sn(std::size_t(r.w));
  for (int x = 0; x < r.w; ++x) {
    const double a = 2 * std::numbers::pi * x / l;
    cs[std::size_t(x)] = std::cos(a);
    sn[std::size_t(x)] = std::sin(a);
  }
  std::complex<double> sum = 0;
  for (std::size_t k = 0; k < r.rows(); ++k) {
    const double* z = r.row(k);
    double c = 0, s = 0;
    for (int x = 0; x < r.w; ++x) {
      c += z[x] * cs[std::size_t(x)];
      s += z[x] * sn[std::size_t(x)];
    }
    sum += std::complex<double>(c, -s);
  }
  return sum;
}

double statistic(const Rasters& r, double l) {
  std::vector<double> perRow(r.rows());
  parallelFor(r.rows(), [&](std::size_t k) { perRow[k] = std::abs(correlate(r.row(k), r.w, l)); }, 8);
  double sum = 0;
  for (double v : perRow) sum += v;
  return sum;
}

// Step: the peak, preferring a longer wavelength whose own local peak is nearly as high.
int pickWavelength(const std::vector<double>& spectrum, double harmonicFraction) {
  const int maxL = int(spectrum.size()) - 1;
  int best = 2;
  for (int l = 3; l <= maxL; ++l)
    if (spectrum[std::size_t(l)] > spectrum[std::size_t(best)]) best = l;
  const double bar = harmonicFraction * spectrum[std::size_t(best)];
  for (int l = maxL - 1; l > best; --l)
    if (spectrum[std::size_t(l)] >= bar && spectrum[std::size_t(l)] >= spectrum[std::size_t(l) - 1] && spectrum[std::size_t(l)] >= spectrum[std::size_t(l) + 1])
      return l;
  return best;
}

// sum over x < n of (z[x] - ((1 - t) z[x + whole] + t z[x + whole + 1]))^2, in four lanes.
CUTAWAY_CLONES double squaredShiftDifference(const double* z, int n, int whole, double t) {
  typedef double Lanes __attribute__((vector_size(32)));
  Lanes sum = {0, 0, 0, 0};
  const double u = 1 - t;
  int x = 0;
  for (; x + 4 <= n; x += 4) {
    Lanes a, b, c;
    std::memcpy(&a, z + x, sizeof a);
    std::memcpy(&b, z + x + whole, sizeof b);
    std::memcpy(&c, z + x + whole + 1, sizeof c);
    const Lanes d = a - (u * b + t * c);
    sum += d * d;
  }
  for (int k = 0; x < n; ++x, ++k) {
    const double d = z[x] - (u * z[x + whole] + t * z[x + whole + 1]);
    sum[k] += d * d;
  }
  return (sum[0] + sum[1]) + (sum[2] + sum[3]);
}

// The mean squared difference between the rasters and themselves shifted by `shift` pixels
// (linear interpolation between pixels): zero at the period of an exactly periodic raster.
double shiftedDifference(const Rasters& r, double shift) {
  const int whole = int(std::floor(shift));
  const double t = shift - whole;
  const int n = r.w - whole - 1;
  if (n < 1) return 1e300;
  std::vector<double> perRow(r.rows());
  parallelFor(r.rows(), [&](std::size_t k) { perRow[k] = squaredShiftDifference(r.row(k), n, whole, t); }, 8);
  double sum = 0;
  for (double v : perRow) sum += v;
  return sum / n;
}

// Golden-section search for the minimum of f in [a, b], to `tolerance`.
template <class F>
double goldenMinimum(F&& f, double a, double b, double tolerance) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > tolerance) {
    if (fc <= fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

// Step: the wavelength below a pixel. The spectrum's peak is biased when the stroke holds few
// periods (the window's leakage: 5% at 2.5 periods), so the period is taken where the rasters
// best match themselves shifted, searched within 12% of the peak (a scan, then golden section
// to 1e-3 pixel around the best step).
double refineWavelength(const Rasters& r, int peak) {
  const double lo = std::max(2.0, 0.88 * peak), hi = std::min(double(r.w) / 1.5, 1.12 * peak);
  if (!(hi > lo)) return double(peak);
  const int steps = 16;
  const double step = (hi - lo) / steps;
  int best = 0;
  double bestValue = 1e300;
  for (int i = 0; i <= steps; ++i)
    if (const double v = shiftedDifference(r, lo + i * step); v < bestValue) bestValue = v, best = i;
  const double a = std::max(lo, lo + (best - 1) * step), b = std::min(hi, lo + (best + 1) * step);
  return goldenMinimum([&](double s) { return shiftedDifference(r, s); }, a, b, 1e-3);
}

// Step: the cuts at the depth maxima of the fundamental, and the elements whose centers lie on
// the stroke.
std::vector<double> elementBoundaries(const Rasters& r, double l, double lo, double hi) {
  const std::complex<double> z = summedCorrelation(r, l);
  const double phase = std::atan2(-z.imag(), z.real());  // z(x) ~ A cos(2 pi x / l - phase)
  const double origin = r.first + 0.5 + l * phase / (2 * std::numbers::pi);  // a depth maximum
  // The first cut whose element's center is on the stroke, then every one after it.
  double b = origin + l * std::ceil((lo - 0.5 * l - origin) / l);
  std::vector<double> cuts;
  for (; b + 0.5 * l <= hi + 1e-9; b += l) cuts.push_back(b);
  if (!cuts.empty()) cuts.push_back(cuts.back() + l);
  return cuts;
}

}  // namespace

namespace {

std::vector<double> spectrumOf(const Rasters& r) {
  const int maxL = r.w / 2;
  const RootTables roots(maxL);
  // Rasters in fixed chunks, each summed on its own and the chunks added in order: the same
  // result on any number of threads.
  constexpr std::size_t kChunk = 16;
  const std::size_t chunks = (r.rows() + kChunk - 1) / kChunk;
  std::vector<std::vector<double>> partial(chunks, std::vector<double>(std::size_t(maxL) + 1, 0.0));
  parallelFor(chunks, [&](std::size_t c) {
    std::vector<float> rows;
    blockSpectrum(r, c * kChunk, std::min(r.rows(), (c + 1) * kChunk), roots, rows, partial[c]);
  });
  std::vector<double> out(std::size_t(maxL) + 1, 0.0);
  for (const auto& p : partial)
    for (std::size_t l = 0; l < out.size(); ++l) out[l] += p[l];
  return out;
}

}  // namespace

std::vector<double> repetitionSpectrum(const DepthImage& image, const RepetitionSpan& span) { return spectrumOf(gatherRasters(image, span)); }

std::vector<double> repetitionSpectrumReference(const DepthImage& image, const RepetitionSpan& span) {
  const Rasters r = gatherRasters(image, span);
  std::vector<double> out(std::size_t(r.w / 2) + 1, 0.0);
  for (int l = 2; l <= r.w / 2; ++l)
    for (std::size_t k = 0; k < r.rows(); ++k) out[std::size_t(l)] += std::abs(correlate(r.row(k), r.w, l));
  return out;
}

double repetitionStatistic(const DepthImage& image, const RepetitionSpan& span, double wavelength) {
  if (!(wavelength > 0) || !std::isfinite(wavelength))
    throw Error(ErrorCode::InvalidArgument, "a wavelength must be positive, got " + std::to_string(wavelength));
  return statistic(gatherRasters(image, span), wavelength);
}

Repetition analyzeRepetition(const DepthImage& image, const RepetitionSpan& span, const RepetitionOptions& options) {
  if (!(options.minProminence > 1) || !(options.harmonicFraction > 0 && options.harmonicFraction <= 1) ||
      !(options.minCorrelation > -1 && options.minCorrelation < 1))
    throw Error(ErrorCode::InvalidArgument,
                "repetition options out of range: minProminence must be > 1, harmonicFraction in (0, 1], minCorrelation in (-1, 1)");
  Repetition out;
  const Rasters r = gatherRasters(image, span);
  out.spectrum = spectrumOf(r);
  const int maxL = int(out.spectrum.size()) - 1;
  if (maxL < 3) throw Error(ErrorCode::InvalidArgument, "no repetition found: the stroke is too short to hold 2 elements");
  const int peak = pickWavelength(out.spectrum, options.harmonicFraction);
  double mean = 0;
  for (int l = 2; l <= maxL; ++l) mean += out.spectrum[std::size_t(l)];
  mean /= (maxL - 1);
  out.prominence = mean > 0 ? out.spectrum[std::size_t(peak)] / mean : 0.0;
  if (peak >= maxL)
    throw Error(ErrorCode::InvalidArgument, "no repetition found: the strongest wavelength is the longest tried (" + std::to_string(maxL) +
                                                " pixels): the stroke covers fewer than 2 elements, or the part does not repeat");
  if (out.prominence < options.minProminence)
    throw Error(ErrorCode::InvalidArgument, "no repetition found: the strongest wavelength (" + std::to_string(peak) + " pixels) stands only " +
                                                std::to_string(out.prominence) + " times above the spectrum's mean (needs " +
                                                std::to_string(options.minProminence) + ")");
  out.wavelength = options.refine ? refineWavelength(r, peak) : double(peak);
  // A repetition looks like itself one element along: the rasters' correlation with
  // themselves shifted by the wavelength, 1 - D / (2 variance).
  double variance = 0;
  for (double v : r.values) variance += v * v;
  variance /= r.w;
  out.correlation = variance > 0 ? 1 - shiftedDifference(r, out.wavelength) / (2 * variance) : 0.0;
  if (out.correlation < options.minCorrelation)
    throw Error(ErrorCode::InvalidArgument, "no repetition found: the part one wavelength (" + std::to_string(out.wavelength) +
                                                " pixels) along matches itself with a correlation of only " + std::to_string(out.correlation) +
                                                " (needs " + std::to_string(options.minCorrelation) + ")");
  out.boundaries = elementBoundaries(r, out.wavelength, std::min(span.from, span.to), std::max(span.from, span.to));
  out.elements = out.boundaries.empty() ? 0 : int(out.boundaries.size()) - 1;
  if (out.elements < 2)
    throw Error(ErrorCode::InvalidArgument, "no repetition found: only " + std::to_string(out.elements) + " element of " +
                                                std::to_string(out.wavelength) + " pixels has its center on the stroke");
  return out;
}

}  // namespace cutaway::repeat
