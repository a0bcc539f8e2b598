#include "asc_fish/core/learning/mlp.h"

#include "asc_fish/core/learning/small_gemm.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace asc_fish {

const char* activationName(Activation a) { return a == Activation::kRelu ? "relu" : "tanh"; }

Activation activationFromName(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  throw std::invalid_argument("activation '" + name + "' is not tanh or relu");
}

template <typename S>
Mlp<S>::Mlp(int input_size, const std::vector<int>& hidden_sizes, int output_size, Activation activation)
    : activation_(activation) {
  sizes_.push_back(input_size);
  sizes_.insert(sizes_.end(), hidden_sizes.begin(), hidden_sizes.end());
  sizes_.push_back(output_size);
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    if (sizes_[i] < 1) {
      throw std::invalid_argument("Mlp: layer " + std::to_string(i) + " has size " +
                                  std::to_string(sizes_[i]) + "; every size must be >= 1");
    }
  }
  Eigen::Index n = 0;
  for (int l = 0; l < numLayers(); ++l) {
    offsets_.push_back(n);
    n += static_cast<Eigen::Index>(sizes_[l + 1]) * (sizes_[l] + 1);
  }
  params_ = Vector::Zero(n);
}

template <typename S>
void Mlp<S>::initialise(Rng& rng) {
  for (int l = 0; l < numLayers(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes_[l]));
    const Eigen::Index count = static_cast<Eigen::Index>(sizes_[l + 1]) * (sizes_[l] + 1);
    for (Eigen::Index i = 0; i < count; ++i) {
      params_[offsets_[l] + i] = static_cast<S>(rng.uniform(-bound, bound));
    }
  }
}

template <typename S>
typename Mlp<S>::MatrixMap Mlp<S>::weights(int l, Vector& flat) const {
  return MatrixMap(flat.data() + offsets_[l], sizes_[l + 1], sizes_[l]);
}

template <typename S>
typename Mlp<S>::ConstMatrixMap Mlp<S>::weights(int l, const Vector& flat) const {
  return ConstMatrixMap(flat.data() + offsets_[l], sizes_[l + 1], sizes_[l]);
}

template <typename S>
typename Mlp<S>::VectorMap Mlp<S>::biases(int l, Vector& flat) const {
  return VectorMap(flat.data() + offsets_[l] + sizes_[l + 1] * sizes_[l], sizes_[l + 1]);
}

template <typename S>
typename Mlp<S>::ConstVectorMap Mlp<S>::biases(int l, const Vector& flat) const {
  return ConstVectorMap(flat.data() + offsets_[l] + sizes_[l + 1] * sizes_[l], sizes_[l + 1]);
}

template <typename S>
const typename Mlp<S>::Matrix& Mlp<S>::forward(const Eigen::Ref<const Matrix>& x,
                                               Cache& cache) const {
  if (x.rows() != inputSize()) {
    throw std::invalid_argument("Mlp::forward: input has " + std::to_string(x.rows()) +
                                " rows, the network takes " + std::to_string(inputSize()));
  }
  const int layers = numLayers();
  cache.a.resize(layers + 1);
  cache.a[0] = x;
  for (int l = 0; l < layers; ++l) {
    const auto w = weights(l, params_);
    const Eigen::Map<const Vector> b(params_.data() + offsets_[l] + w.size(), sizes_[l + 1]);
    Matrix& out = cache.a[l + 1];
    out.resize(sizes_[l + 1], x.cols());
    const GemmActivation act = l + 1 == layers               ? GemmActivation::kNone
                               : activation_ == Activation::kRelu ? GemmActivation::kRelu
                                                                  : GemmActivation::kTanh;
    smallGemm<S>(w.rows(), x.cols(), w.cols(), w.data(), w.rows(), cache.a[l].data(), 1,
                 cache.a[l].rows(), out.data(), out.rows(), false, b.data(), act);
  }
  return cache.a.back();
}

namespace {
// out = rows [from, w.cols()) of w^T * cache.delta. The product wants its left operand's rows
// contiguous, so w is transposed once into the cache (a few thousand copies against the product's
// hundreds of thousands of multiply-adds). Rows past smallGemm's last full packet are each computed
// on their own (smallGemmPacketRows), so when every row asked for is one of them they are computed
// alone, with the same arithmetic; otherwise all rows are, and the ones asked for copied.
template <typename S, typename W, typename Cache, typename Out>
void inputGradient(const W& w, Cache& cache, Out& out, Eigen::Index from = 0) {
  cache.wt.resize(w.cols(), w.rows());
  smallTranspose<S>(w.rows(), w.cols(), w.data(), w.rows(), cache.wt.data());
  const Eigen::Index m = cache.wt.rows(), n = cache.delta.cols();
  const Eigen::Index first = from == 0 || from >= smallGemmPacketRows<S>(m) ? from : 0;
  auto& dst = first == from ? out : cache.delta_next;
  dst.resize(m - first, n);
  smallGemm<S>(m - first, n, cache.wt.cols(), cache.wt.data() + first, m, cache.delta.data(), 1,
               cache.delta.rows(), dst.data(), dst.rows(), false, nullptr);
  if (first != from) out = cache.delta_next.bottomRows(m - from);
}
}  // namespace

template <typename S>
void Mlp<S>::backward(Cache& cache, const Eigen::Ref<const Matrix>& d_out, Vector* grad,
                      Matrix* d_input, Eigen::Index input_from) const {
  const int layers = numLayers();
  if (static_cast<int>(cache.a.size()) != layers + 1 || d_out.rows() != outputSize() ||
      d_out.cols() != cache.a[0].cols()) {
    throw std::invalid_argument("Mlp::backward: d_out does not match the cached forward");
  }
  if (input_from < 0 || input_from >= inputSize()) {
    throw std::invalid_argument("Mlp::backward: input_from " + std::to_string(input_from) + " is not in [0, " +
                                std::to_string(inputSize()) + ")");
  }
  cache.delta = d_out;
  for (int l = layers - 1; l >= 0; --l) {
    const auto w = weights(l, params_);
    if (grad != nullptr) {
      auto gw = weights(l, *grad);
      // gw += delta * a[l]^T, a[l] read transposed in place.
      smallGemm<S>(gw.rows(), gw.cols(), cache.delta.cols(), cache.delta.data(), cache.delta.rows(),
                   cache.a[l].data(), cache.a[l].rows(), 1, gw.data(), gw.rows(), true, nullptr);
      Eigen::Map<Vector> gb(grad->data() + offsets_[l] + w.size(), sizes_[l + 1]);
      gb += cache.delta.rowwise().sum();
    }
    if (l > 0) {
      inputGradient<S>(w, cache, cache.delta_next);
      // From the activation kept by forward: tanh' = 1 - tanh^2; relu' = 1 where the output is > 0.
      if (activation_ == Activation::kRelu) {
        cache.delta_next = (cache.a[l].array() > S(0)).select(cache.delta_next, S(0));
      } else {
        cache.delta_next.array() *= (S(1) - cache.a[l].array().square());
      }
      cache.delta.swap(cache.delta_next);
    } else if (d_input != nullptr) {
      inputGradient<S>(w, cache, *d_input, input_from);
    }
  }
}

template <typename S>
double Mlp<S>::forwardFlops(int n) const {
  double f = 0.0;
  for (int l = 0; l < numLayers(); ++l) f += 2.0 * sizes_[l] * sizes_[l + 1] * n;
  return f;
}

template <typename S>
double Mlp<S>::backwardFlops(int n, bool with_input_gradient) const {
  double f = 0.0;
  for (int l = 0; l < numLayers(); ++l) {
    const double mac = static_cast<double>(sizes_[l]) * sizes_[l + 1] * n;
    f += 2.0 * mac;                                   // weight gradient
    if (l > 0 || with_input_gradient) f += 2.0 * mac;  // gradient to the layer's input
  }
  return f;
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace asc_fish
