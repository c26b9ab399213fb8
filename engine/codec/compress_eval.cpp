#include "engine/codec/compress_eval.h"

#include "engine/btf/synthetic.h"
#include "engine/sh/basis.h"
#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace btf::engine {
namespace {

using MatrixF = Eigen::MatrixXf;
using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

MatrixF basisFloat(int bands, const std::vector<Eigen::Vector3d>& dirs) {
  return shBasisMatrix(bands, dirs).cast<float>();
}

struct TexelErrors {
  double train = 0, trainQuantized = 0, heldOut = 0, heldOutQuantized = 0, peak = 0;
};

double psnr(double peak, double rmse) {
  return rmse > 0 && peak > 0 ? 20 * std::log10(peak / rmse) : std::numeric_limits<double>::infinity();
}

}  // namespace

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> heldOutPairs(int count, double maxThetaDeg,
                                                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double zMin = std::cos(maxThetaDeg * std::numbers::pi / 180);
  auto draw = [&] {
    const double z = 1 - uniform() * (1 - zMin);
    const double phi = 2 * std::numbers::pi * uniform();
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
  };
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d light = draw();
    pairs.emplace_back(light, draw());
  }
  return pairs;
}

CompressEvaluation evaluateCompression(const BtfSource& source, const CoefficientStore& store,
                                       const LayerQuantization& quantization, const ShBtfShape& shape,
                                       const CompressOptions& options) {
  const int width = shape.width, height = shape.height, layers = shape.layers();
  const int kl = shape.lightCoefficients(), kv = shape.viewCoefficients();
  const int numLights = static_cast<int>(source.lights().size());
  const int numViews = static_cast<int>(source.views().size());
  const int stride = std::max(
      1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(width) * height / options.evalTexels))));

  const MatrixF yLights = basisFloat(shape.lightBands, source.lights().vectors());  // L × kl
  const MatrixF yViews = basisFloat(shape.viewBands, source.views().vectors());     // V × kv
  const auto synthetic = source.synthetic();
  double maxTheta = 0;
  for (const auto& d : source.lights().directions()) maxTheta = std::max(maxTheta, d.thetaDeg);
  for (const auto& d : source.views().directions()) maxTheta = std::max(maxTheta, d.thetaDeg);
  const auto pairs = synthetic ? heldOutPairs(options.heldOutDirections, maxTheta, options.seed)
                               : std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>{};
  const int numPairs = static_cast<int>(pairs.size());
  MatrixF yPairLights(kl, numPairs), yPairViews(kv, numPairs);
  for (int p = 0; p < numPairs; ++p) {
    yPairLights.col(p) = evalSh(shape.lightBands, pairs[static_cast<std::size_t>(p)].first).cast<float>();
    yPairViews.col(p) = evalSh(shape.viewBands, pairs[static_cast<std::size_t>(p)].second).cast<float>();
  }

  CompressEvaluation result;
  std::vector<float> row(source.floatsPerRow());
  std::vector<float> coefficients(static_cast<std::size_t>(width) * layers);
  std::vector<std::uint8_t> quantized(coefficients.size());
  std::vector<float> dequantized(coefficients.size());
  std::vector<TexelErrors> errors;
  for (int y = 0; y < height; y += stride) {
    source.readRows(y, y + 1, row.data());
    store.readRows(y, 1, coefficients);
    quantization.quantize(coefficients, quantized);
    quantization.dequantize(quantized, dequantized);
    const int texelsInRow = (width + stride - 1) / stride;
    std::vector<TexelErrors> rowErrors(static_cast<std::size_t>(texelsInRow));
#pragma omp parallel for schedule(dynamic, 4)
    for (int i = 0; i < texelsInRow; ++i) {
      const int x = i * stride;
      TexelErrors& e = rowErrors[static_cast<std::size_t>(i)];
      std::vector<Eigen::Vector3f> exact(static_cast<std::size_t>(numPairs));
      for (int p = 0; p < numPairs; ++p) {
        const auto& [light, view] = pairs[static_cast<std::size_t>(p)];
        exact[static_cast<std::size_t>(p)] = synthetic->evaluate(x, y, light, view);
      }
      for (int c = 0; c < source.channels(); ++c) {
        const std::size_t offset = (static_cast<std::size_t>(x) * layers) + static_cast<std::size_t>(c) * kl * kv;
        const Eigen::Map<const RowMatrixF> cf(coefficients.data() + offset, kl, kv);
        const Eigen::Map<const RowMatrixF> cq(dequantized.data() + offset, kl, kv);
        const Eigen::Map<const MatrixF> truth(row.data() + (static_cast<std::size_t>(x) * source.channels() + c) *
                                                               numViews * numLights,
                                              numLights, numViews);
        const MatrixF reconF = yLights * (cf * yViews.transpose());
        const MatrixF reconQ = yLights * (cq * yViews.transpose());
        e.train += (reconF - truth).cast<double>().squaredNorm();
        e.trainQuantized += (reconQ - truth).cast<double>().squaredNorm();
        e.peak = std::max(e.peak, static_cast<double>(truth.maxCoeff()));
        if (numPairs > 0) {
          const MatrixF tf = cf * yPairViews;  // kl × P
          const MatrixF tq = cq * yPairViews;
          const Eigen::RowVectorXf vf = yPairLights.cwiseProduct(tf).colwise().sum();
          const Eigen::RowVectorXf vq = yPairLights.cwiseProduct(tq).colwise().sum();
          for (int p = 0; p < numPairs; ++p) {
            const double truth = exact[static_cast<std::size_t>(p)][c];
            e.heldOut += (vf[p] - truth) * (vf[p] - truth);
            e.heldOutQuantized += (vq[p] - truth) * (vq[p] - truth);
          }
        }
      }
    }
    errors.insert(errors.end(), rowErrors.begin(), rowErrors.end());

  }

  TexelErrors sum;
  for (const TexelErrors& e : errors) {
    sum.train += e.train;
    sum.trainQuantized += e.trainQuantized;
    sum.heldOut += e.heldOut;
    sum.heldOutQuantized += e.heldOutQuantized;
    sum.peak = std::max(sum.peak, e.peak);
  }
  result.texels = static_cast<int>(errors.size());
  result.peakValue = sum.peak;
  const double trainCount = static_cast<double>(errors.size()) * source.channels() * numLights * numViews;
  result.train = {std::sqrt(sum.train / trainCount), std::sqrt(sum.trainQuantized / trainCount), 0, 0,
                  static_cast<std::uint64_t>(trainCount)};
  result.train.psnr = psnr(sum.peak, result.train.rmse);
  result.train.psnrQuantized = psnr(sum.peak, result.train.rmseQuantized);
  if (numPairs > 0) {
    const double count = static_cast<double>(errors.size()) * source.channels() * numPairs;
    result.heldOut = {std::sqrt(sum.heldOut / count), std::sqrt(sum.heldOutQuantized / count), 0, 0,
                      static_cast<std::uint64_t>(count)};
    result.heldOut.psnr = psnr(sum.peak, result.heldOut.rmse);
    result.heldOut.psnrQuantized = psnr(sum.peak, result.heldOut.rmseQuantized);
  }
  return result;
}

}  // namespace btf::engine
