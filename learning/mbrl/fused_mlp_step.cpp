// o + W2ᵀ relu(W1ᵀ [o, a] + b1) + b2 for a batch of rows, the hidden layer
// never leaving the core: float32, eight hidden units at a time (GCC/Clang
// vector extensions: AVX with -mavx2, SSE pairs otherwise), four rows at a time
// so each weight vector loaded serves four rows, the outputs' sums held in
// registers (their count of vectors a template argument); four rows of 0/1
// actions start from a table of their patterns' first-layer terms. Block sizes
// measured on the development machine (Zen 1): 4 rows × 2 vectors was the
// fastest of nine. See compiled_mlp_step.py.

#include <algorithm>
#include <cstring>
#include <new>
#include <vector>

namespace {

typedef float v8 __attribute__((vector_size(32)));
constexpr int kLanes = 8;
constexpr int kRows = 4;
constexpr int kPair = 2;  // hidden vectors computed together (chunks padded to it)
constexpr int kMaxTabled = 8;  // actions whose 0/1 patterns' first-layer terms are tabled
constexpr int kMaxOutputVectors = 4;  // observations ≤ 32

struct Net {
  int observations, actions, hidden, chunks;
  std::vector<v8> first;   // [(observations + actions) × chunks], input-major
  std::vector<v8> bias;    // [chunks]
  // b1 + W1ᵀ [0, a] of each 0/1 action pattern a, [2^actions × chunks] (empty
  // for more than kMaxTabled actions): rows whose actions are all 0 or 1 start
  // from their pattern's entry and sum only their observations.
  std::vector<v8> table;
  int output_vectors;      // observations / 8, rounded up
  std::vector<v8> last;    // [chunks · 8 × output_vectors], hidden-major
  std::vector<float> last_bias;  // [observations]
};

template <int OV>
void Run(const Net& net, long long rows, const float* o, const float* a, float* out) {
  const int n_o = net.observations, n_a = net.actions, chunks = net.chunks;
  float x[kRows][64];  // each row's [o, a]; the Python side checks the size
  alignas(32) float h[kRows][kPair * kLanes];
  for (long long first = 0; first < rows; first += kRows) {
    const int count = static_cast<int>(std::min<long long>(kRows, rows - first));
    bool tabled = !net.table.empty();
    for (int r = 0; r < kRows; ++r) {
      const long long row = first + std::min(r, count - 1);
      std::memcpy(x[r], o + row * n_o, sizeof(float) * n_o);
      std::memcpy(x[r] + n_o, a + row * n_a, sizeof(float) * n_a);
      for (int k = 0; k < n_a; ++k)
        tabled = tabled && (x[r][n_o + k] == 0.0f || x[r][n_o + k] == 1.0f);
    }
    const v8* start[kRows];
    for (int r = 0; r < kRows; ++r) {
      int pattern = 0;
      for (int k = 0; tabled && k < n_a; ++k) pattern |= (x[r][n_o + k] == 1.0f) << k;
      start[r] = tabled ? &net.table[static_cast<size_t>(pattern) * chunks]
                        : net.bias.data();
    }
    const int inputs = tabled ? n_o : n_o + n_a;
    v8 y[kRows][OV] = {};
    for (int c = 0; c < chunks; c += kPair) {
      v8 z[kRows][kPair];
      for (int r = 0; r < kRows; ++r)
        for (int p = 0; p < kPair; ++p) z[r][p] = start[r][c + p];
      const v8* w = &net.first[c];
      for (int k = 0; k < inputs; ++k, w += chunks)
        for (int r = 0; r < kRows; ++r) {
          const float xk = x[r][k];
          for (int p = 0; p < kPair; ++p) z[r][p] += xk * w[p];
        }
      const v8 zero = {};
      for (int r = 0; r < kRows; ++r)
        for (int p = 0; p < kPair; ++p) {
          const v8 relu = z[r][p] > zero ? z[r][p] : zero;
          std::memcpy(h[r] + p * kLanes, &relu, sizeof(relu));
        }
      const v8* u = &net.last[static_cast<size_t>(c) * kLanes * OV];
      for (int j = 0; j < kPair * kLanes; ++j, u += OV)
        for (int r = 0; r < kRows; ++r) {
          const float hj = h[r][j];
          for (int v = 0; v < OV; ++v) y[r][v] += hj * u[v];
        }
    }
    for (int r = 0; r < count; ++r)
      for (int q = 0; q < n_o; ++q)
        out[(first + r) * n_o + q] =
            x[r][q] + net.last_bias[q] + y[r][q / kLanes][q % kLanes];
  }
}

}  // namespace

extern "C" {

// Weights as the folded torch step holds them (row-major float32): first_o
// (observations × hidden), first_a (actions × hidden), first_b (hidden),
// last_w (hidden × observations), last_b (observations). Copied. Null for more
// than 4 · 8 observations.
void* drakeloop_mlp_create(int observations, int actions, int hidden,
                           const float* first_o, const float* first_a,
                           const float* first_b, const float* last_w,
                           const float* last_b) {
  Net* net = new (std::nothrow) Net;
  if (net == nullptr) return nullptr;
  net->observations = observations;
  net->actions = actions;
  net->hidden = hidden;
  net->chunks = (hidden + kPair * kLanes - 1) / (kPair * kLanes) * kPair;
  const int inputs = observations + actions;
  const v8 zero = {};
  net->first.assign(static_cast<size_t>(inputs) * net->chunks, zero);
  net->bias.assign(net->chunks, zero);
  net->output_vectors = (observations + kLanes - 1) / kLanes;
  if (net->output_vectors > kMaxOutputVectors) {
    delete net;
    return nullptr;
  }
  net->last.assign(static_cast<size_t>(net->chunks) * kLanes * net->output_vectors, zero);
  net->last_bias.assign(last_b, last_b + observations);
  for (int j = 0; j < hidden; ++j) {
    const int c = j / kLanes, lane = j % kLanes;
    for (int k = 0; k < observations; ++k)
      net->first[k * net->chunks + c][lane] = first_o[k * hidden + j];
    for (int k = 0; k < actions; ++k)
      net->first[(observations + k) * net->chunks + c][lane] = first_a[k * hidden + j];
    net->bias[c][lane] = first_b[j];
    for (int q = 0; q < observations; ++q)
      net->last[j * net->output_vectors + q / kLanes][q % kLanes] =
          last_w[j * observations + q];
  }
  if (actions <= kMaxTabled) {
    net->table.assign(static_cast<size_t>(net->chunks) << actions, zero);
    for (int pattern = 0; pattern < (1 << actions); ++pattern)
      for (int c = 0; c < net->chunks; ++c) {
        v8 sum = net->bias[c];
        for (int k = 0; k < actions; ++k)
          if (pattern >> k & 1) sum += net->first[(observations + k) * net->chunks + c];
        net->table[static_cast<size_t>(pattern) * net->chunks + c] = sum;
      }
  }
  return net;
}

void drakeloop_mlp_free(void* handle) { delete static_cast<Net*>(handle); }

// rows × observations `o`, rows × actions `a` → rows × observations `out`.
void drakeloop_mlp_step(const void* handle, long long rows, const float* o,
                        const float* a, float* out) {
  const Net& net = *static_cast<const Net*>(handle);
  switch (net.output_vectors) {
    case 1: return Run<1>(net, rows, o, a, out);
    case 2: return Run<2>(net, rows, o, a, out);
    case 3: return Run<3>(net, rows, o, a, out);
    default: return Run<4>(net, rows, o, a, out);
  }
}

}  // extern "C"
