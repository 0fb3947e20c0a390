#pragma once
// Differentiable operations on tape Vars. Every function appends one node to the tape
// of its first argument; all inputs must live on the same tape. Shapes are checked and
// mismatches throw std::invalid_argument.
//
// Axis convention: the axis names the dimension that is reduced or normalised over.
//   Axis::Rows  -> across rows, one result per column (R x C -> 1 x C)
//   Axis::Cols  -> across columns, one result per row (R x C -> R x 1)
// So log_softmax(logits, Axis::Cols) normalises each sample's (row's) logits.
#include "ho2/ad/tape.hpp"

#include <span>
#include <type_traits>
#include <vector>

namespace ho2 {

enum class Axis { Rows, Cols };

template <class T>
using ScalarOf = std::type_identity_t<T>;  // non-deduced scalar argument: x * 2.0 works for float Vars

// ---- linear algebra ----
// a (m x k) times b (k x n).
template <class T> BasicVar<T> matmul(BasicVar<T> a, BasicVar<T> b);
// x (R x C) plus bias b (1 x C) on every row.
template <class T> BasicVar<T> add_bias(BasicVar<T> x, BasicVar<T> b);
// The dense layer x W + b (x R x in, W in x out) as one node, b a row (1 x out, added
// to every row: same values and gradients as add_bias(matmul(x, W), b), one output
// pass fewer) or a matrix (R x out: x W + b, e.g. a part of the product computed once
// for rows that share it).
template <class T> BasicVar<T> linear(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b);
// elu(x W + b) as one node, the activation applied as the product is stored and the
// backward reading the output only: same values and gradients as elu(linear(x, W, b)).
template <class T> BasicVar<T> linear_elu(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b);
// A torso's last elu layer and a one-column per-row head on it, Q = elu(x W + b) w_h +
// c_h with h = head[r] (head_weight (H * cols(W)) x 1, head_bias H x 1): the same
// values as multi_head_linear(linear_elu(x, W, b), head_weight, head_bias, head). When
// no input records a gradient (target networks) it is one product whose store reduces
// each row into its Q and never writes the hidden layer; otherwise it is those two ops.
template <class T>
BasicVar<T> linear_elu_head(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, BasicVar<T> head_weight,
                            BasicVar<T> head_bias, std::span<const int> head);
// Transpose.
template <class T> BasicVar<T> transpose(BasicVar<T> x);

// ---- convolution ----
// A batch of images, one image per row, channels last: row n holds image n's
// height x width x channels values, pixel (i, j) channel c at (i * width + j) *
// channels + c. A square kernel with stride and zero padding maps it to
// out_height() x out_width() x filters in the same layout, so a torso's flatten is
// free.
struct Conv2dShape {
  int height = 0, width = 0, channels = 0;
  int kernel = 1, stride = 1, padding = 0;
  int out_height() const { return (height + 2 * padding - kernel) / stride + 1; }
  int out_width() const { return (width + 2 * padding - kernel) / stride + 1; }
};
// x (N x height*width*channels) convolved with w ((kernel * kernel * channels) x
// filters, rows in (kernel row, kernel column, channel) order) plus the bias row b
// (1 x filters): N x (out_height * out_width * filters). im2col and one product
// (ho2/ad/gemm.hpp) per chunk of images; the backward recomputes the columns, so a
// node holds its output only, whatever the batch.
template <class T> BasicVar<T> conv2d(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, const Conv2dShape& shape);
// elu(conv2d(x, w, b)) as one node, the activation applied as the product is stored
// and the backward reading the output only (as linear_elu).
template <class T> BasicVar<T> conv2d_elu(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, const Conv2dShape& shape);

// ---- broadcasting binary ops: each dimension must match or be 1 in one operand ----
// (row vectors 1 x C, column vectors R x 1 and 1 x 1 scalars broadcast).
// Elementwise a + b.
template <class T> BasicVar<T> add(BasicVar<T> a, BasicVar<T> b);
// Elementwise a - b.
template <class T> BasicVar<T> sub(BasicVar<T> a, BasicVar<T> b);
// Elementwise a * b.
template <class T> BasicVar<T> mul(BasicVar<T> a, BasicVar<T> b);
// Elementwise a / b.
template <class T> BasicVar<T> div(BasicVar<T> a, BasicVar<T> b);

// ---- scalar ops ----
// alpha * x + beta, elementwise (the op behind every Var-scalar operator).
template <class T> BasicVar<T> affine(BasicVar<T> x, ScalarOf<T> alpha, ScalarOf<T> beta);

// ---- elementwise unary ops ----
template <class T> BasicVar<T> exp(BasicVar<T> x);          // e^x
template <class T> BasicVar<T> log(BasicVar<T> x);          // natural log
template <class T> BasicVar<T> tanh(BasicVar<T> x);         // hyperbolic tangent
template <class T> BasicVar<T> elu(BasicVar<T> x);          // x > 0 ? x : e^x - 1
template <class T> BasicVar<T> relu(BasicVar<T> x);         // max(x, 0)
template <class T> BasicVar<T> softplus(BasicVar<T> x);     // log(1 + e^x), overflow-safe
template <class T> BasicVar<T> sigmoid(BasicVar<T> x);      // 1 / (1 + e^-x)
template <class T> BasicVar<T> log_sigmoid(BasicVar<T> x);  // log sigmoid(x) = -softplus(-x), stable
template <class T> BasicVar<T> square(BasicVar<T> x);       // x^2
template <class T> BasicVar<T> sqrt(BasicVar<T> x);         // square root

// ---- reductions ----
template <class T> BasicVar<T> sum(BasicVar<T> x);              // sum of all entries, 1 x 1
template <class T> BasicVar<T> mean(BasicVar<T> x);             // mean of all entries, 1 x 1
template <class T> BasicVar<T> sum(BasicVar<T> x, Axis axis);   // sum along axis (see top)
template <class T> BasicVar<T> mean(BasicVar<T> x, Axis axis);  // mean along axis

// ---- normalisation along an axis (rows of -inf are allowed and give -inf / 0) ----
template <class T> BasicVar<T> logsumexp(BasicVar<T> x, Axis axis);    // log sum exp, max-shifted
template <class T> BasicVar<T> log_softmax(BasicVar<T> x, Axis axis);  // x - logsumexp(x)
template <class T> BasicVar<T> softmax(BasicVar<T> x, Axis axis);      // exp(log_softmax(x))
// Per-row layer norm: (x - mean_row) / sqrt(var_row + eps) * gain + bias; gain, bias 1 x C.
template <class T>
BasicVar<T> layer_norm(BasicVar<T> x, BasicVar<T> gain, BasicVar<T> bias, ScalarOf<T> eps = ScalarOf<T>(1e-5));
// tanh(layer_norm(x, gain, bias, eps)) as one node (the torsos' first layer).
template <class T>
BasicVar<T> layer_norm_tanh(BasicVar<T> x, BasicVar<T> gain, BasicVar<T> bias, ScalarOf<T> eps = ScalarOf<T>(1e-5));

// ---- layout ----
// Side-by-side concatenation of blocks with equal row counts.
template <class T> BasicVar<T> concat_cols(const std::vector<BasicVar<T>>& xs);
template <class T> BasicVar<T> concat_cols(std::initializer_list<BasicVar<T>> xs);
// Stacked concatenation of blocks with equal column counts.
template <class T> BasicVar<T> concat_rows(const std::vector<BasicVar<T>>& xs);
template <class T> BasicVar<T> concat_rows(std::initializer_list<BasicVar<T>> xs);
// Columns [begin, begin + count).
template <class T> BasicVar<T> slice_cols(BasicVar<T> x, int begin, int count);
// Rows [begin, begin + count).
template <class T> BasicVar<T> slice_rows(BasicVar<T> x, int begin, int count);
// Time-major segment layout (row = t * batch + b): the batch x K block of step t.
template <class T> BasicVar<T> time_step(BasicVar<T> x, int t, int batch);
// Inverse of time_step: T blocks of batch rows stacked into (T * batch) x K.
template <class T> BasicVar<T> stack_time(const std::vector<BasicVar<T>>& steps);
// Row-major reshape (same entry order): e.g. (T*B) x K <-> T x (B*K).
template <class T> BasicVar<T> reshape(BasicVar<T> x, int rows, int cols);
// out.row(i) = x.row(index[i]); out has index.size() rows (gradients scatter-add back).
template <class T> BasicVar<T> gather_rows(BasicVar<T> x, std::span<const int> index);
// out(i, 0) = x(i, index[i]); index.size() == x.rows() (per-row pick, e.g. chosen option).
template <class T> BasicVar<T> gather_entries(BasicVar<T> x, std::span<const int> index);
// Same value, no gradient flows through (MPO weights, target quantities).
template <class T> BasicVar<T> stop_gradient(BasicVar<T> x);
// Constant index.size() x classes indicator rows: out(r, index[r]) = 1.
template <class T> BasicVar<T> one_hot(BasicTape<T>& tape, std::span<const int> index, int classes);

// ---- per-row multi-head linear layer ----
// Row r uses head h = head[r]: out.row(r) = x.row(r) * W_h + bias.row(h), where
// weight is (H * in) x out with W_h = rows [h*in, (h+1)*in) and bias is H x out.
template <class T>
BasicVar<T> multi_head_linear(BasicVar<T> x, BasicVar<T> weight, BasicVar<T> bias, std::span<const int> head);

// ---- operators: elementwise with broadcasting, and scalars ----
template <class T> BasicVar<T> operator+(BasicVar<T> a, BasicVar<T> b) { return add(a, b); }
template <class T> BasicVar<T> operator-(BasicVar<T> a, BasicVar<T> b) { return sub(a, b); }
template <class T> BasicVar<T> operator*(BasicVar<T> a, BasicVar<T> b) { return mul(a, b); }
template <class T> BasicVar<T> operator/(BasicVar<T> a, BasicVar<T> b) { return div(a, b); }
template <class T> BasicVar<T> operator-(BasicVar<T> x) { return affine(x, ScalarOf<T>(-1), ScalarOf<T>(0)); }
template <class T> BasicVar<T> operator+(BasicVar<T> x, ScalarOf<T> s) { return affine(x, ScalarOf<T>(1), s); }
template <class T> BasicVar<T> operator+(ScalarOf<T> s, BasicVar<T> x) { return affine(x, ScalarOf<T>(1), s); }
template <class T> BasicVar<T> operator-(BasicVar<T> x, ScalarOf<T> s) { return affine(x, ScalarOf<T>(1), -s); }
template <class T> BasicVar<T> operator-(ScalarOf<T> s, BasicVar<T> x) { return affine(x, ScalarOf<T>(-1), s); }
template <class T> BasicVar<T> operator*(BasicVar<T> x, ScalarOf<T> s) { return affine(x, s, ScalarOf<T>(0)); }
template <class T> BasicVar<T> operator*(ScalarOf<T> s, BasicVar<T> x) { return affine(x, s, ScalarOf<T>(0)); }
template <class T> BasicVar<T> operator/(BasicVar<T> x, ScalarOf<T> s) { return affine(x, ScalarOf<T>(1) / s, ScalarOf<T>(0)); }

}  // namespace ho2
