#pragma once
// Mlp: a small fully connected network, tanh (or ReLU) hidden layers and a linear output layer, written by
// hand for batches stored column-major (one sample per column: input size x batch). The networks of
// the compensator are 2 x 32 units, where a general autodiff framework spends most of its time in
// dispatch; here a forward is one matrix product per layer and a backward two.
//
// All parameters live in one flat vector (per layer: W, rows = outputs, column-major, then b), so
// Adam, Polyak averaging and the policy file treat a network as a single array. The per-batch
// intermediates live in a Cache the caller owns, so several forwards can be held for their
// backwards and nothing is allocated once the batch size is steady.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "asc_fish/core/util/random.h"

namespace asc_fish {

// The hidden layers' nonlinearity: tanh (the compensator's networks) or ReLU (RLtools' benchmark
// configuration).
enum class Activation { kTanh, kRelu };
// "tanh" / "relu"; activationFromName throws std::invalid_argument naming any other.
const char* activationName(Activation a);
Activation activationFromName(const std::string& name);

template <typename S>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using VectorMap = Eigen::Map<Vector>;
  using ConstVectorMap = Eigen::Map<const Vector>;

  // Activations of one forward pass: a[0] the input, a[l] the tanh output of hidden layer l,
  // a.back() the (linear) network output. delta is backward's workspace.
  struct Cache {
    std::vector<Matrix> a;
    Matrix delta, delta_next;
    Matrix wt;  // a layer's weights transposed, for the gradient to its input
    const Matrix& output() const { return a.back(); }
  };

  Mlp() = default;
  // Throws std::invalid_argument for a size < 1.
  Mlp(int input_size, const std::vector<int>& hidden_sizes, int output_size,
      Activation activation = Activation::kTanh);

  // PyTorch's default: every weight and bias uniform in +-1/sqrt(fan_in).
  void initialise(Rng& rng);

  Activation activation() const { return activation_; }
  int inputSize() const { return sizes_.front(); }
  int outputSize() const { return sizes_.back(); }
  int numLayers() const { return static_cast<int>(sizes_.size()) - 1; }
  const std::vector<int>& sizes() const { return sizes_; }
  std::vector<int> hiddenSizes() const { return {sizes_.begin() + 1, sizes_.end() - 1}; }
  Eigen::Index numParams() const { return params_.size(); }

  Vector& params() { return params_; }
  const Vector& params() const { return params_; }

  // Layer l's weights (sizes[l+1] x sizes[l]) and biases, as views of params (or of a gradient).
  MatrixMap weights(int l, Vector& flat) const;
  ConstMatrixMap weights(int l, const Vector& flat) const;
  VectorMap biases(int l, Vector& flat) const;
  ConstVectorMap biases(int l, const Vector& flat) const;

  // Forward of a batch x (inputSize x n); returns cache.output() (outputSize x n).
  const Matrix& forward(const Eigen::Ref<const Matrix>& x, Cache& cache) const;

  // Backward of the forward held in cache, for the loss gradient d_out (outputSize x n) w.r.t. the
  // output. Adds the parameter gradient to *grad (numParams; skipped when null) and writes the
  // gradient w.r.t. the input to *d_input (skipped when null).
  // With input_from > 0, *d_input holds the input rows [input_from, inputSize) only (a critic's
  // gradient to its action): the same values as those rows of the whole gradient, to the bit.
  // cache.a[0] (the input) is read only for the parameter gradient, so with grad null it need only
  // have the batch's number of columns.
  void backward(Cache& cache, const Eigen::Ref<const Matrix>& d_out, Vector* grad,
                Matrix* d_input, Eigen::Index input_from = 0) const;

  // FLOPs of one forward / one backward of n samples, counting a multiply-add as two.
  double forwardFlops(int n) const;
  double backwardFlops(int n, bool with_input_gradient) const;

 private:
  std::vector<int> sizes_;
  Activation activation_ = Activation::kTanh;
  std::vector<Eigen::Index> offsets_;  // start of layer l's W in the flat vector; b follows it
  Vector params_;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace asc_fish
