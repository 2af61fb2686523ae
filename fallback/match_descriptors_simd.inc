// match_descriptors (CPU) stages for one SIMD width, included by match_descriptors.cpp once per
// instruction set inside its own namespace, which defines kLanes (queries per vector) and
// kSteps (train rows per pass over d). Every lane does the same IEEE operations in the same
// order whatever the width, so each instruction set gives identical results.

typedef float VecF __attribute__((vector_size(kLanes * sizeof(float))));
typedef int VecI __attribute__((vector_size(kLanes * sizeof(int))));

inline VecF load(const float* p) {
  VecF v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The two nearest candidates so far of each lane's query (squared distances).
struct Nearest2 {
  VecI best, second;
  VecF best_d2, second_d2;
};

// Stage 1: query rows order[b * kLanes .. b * kLanes + kLanes) -> packed[d * kLanes + l],
// zeros past the last row; the block's epipolar lines -> lines[c * kLanes + l] (a, b, c), the
// last line repeated into the padding lanes.
inline void match_descriptors_pack(const KnnJob& job, int b, float* packed, float* lines) {
  for (int l = 0; l < kLanes; ++l) {
    const int i = b * kLanes + l;
    const float* row = i < job.nq ? job.query->ptr<float>(job.order[i]) : nullptr;
    for (int d = 0; d < job.dim; ++d) packed[d * kLanes + l] = row ? row[d] : 0.0f;
    if (job.lines)
      for (int c = 0; c < 3; ++c)
        lines[c * kLanes + l] = job.lines[job.order[i < job.nq ? i : job.nq - 1]][c];
  }
}

// Candidate j with squared distances d2 (lanes where ok) into the two nearest: strictly nearer
// replaces, so among equal distances the lower (earlier) train row stays.
inline void update(Nearest2& s, VecF d2, VecI ok, int j) {
  const VecI jv = VecI{} + j;
  const VecI take_best = ok & ((d2 < s.best_d2) | (s.best < 0));
  const VecI take_second = ok & ~take_best & ((d2 < s.second_d2) | (s.second < 0));
  s.second = take_best ? s.best : (take_second ? jv : s.second);
  s.second_d2 = take_best ? s.best_d2 : (take_second ? d2 : s.second_d2);
  s.best = take_best ? jv : s.best;
  s.best_d2 = take_best ? d2 : s.best_d2;
}

// Lanes whose epipolar line passes within max_d of train row j's point (all lanes without
// the filter); |r| <= max_d written as two comparisons, the same test as the kernel's fabs.
inline VecI row_mask(const KnnJob& job, const float* lines, int j) {
  if (!job.lines) return VecI{} - 1;
  const cv::Point2f pt = job.train_points[j];
  const VecF r = load(lines) * pt.x + load(lines + kLanes) * pt.y + load(lines + 2 * kLanes);
  return (r <= job.max_d) & (r >= -job.max_d);
}

// Whether any lane of m is set: the lanes ORed as 64-bit words (no per-lane extraction).
inline bool any_lane(VecI m) {
  std::uint64_t w[sizeof(VecI) / 8];
  std::memcpy(w, &m, sizeof w);
  std::uint64_t some = 0;
  for (std::uint64_t v : w) some |= v;
  return some != 0;
}

// Steps candidates, train rows rows[0..Steps): squared distances with d ascending
// (acc = acc + (q - t) * (q - t)), then the updates in row order.
template <int Steps>
inline void knn_step(const KnnJob& job, const float* packed, const float* lines, const int* rows,
                     Nearest2& s) {
  const float* t[Steps];
  VecF acc[Steps];
  for (int k = 0; k < Steps; ++k) {
    t[k] = job.train + std::size_t(rows[k]) * job.dim;
    acc[k] = VecF{};
  }
  for (int d = 0; d < job.dim; ++d) {
    const VecF q = load(packed + d * kLanes);
    for (int k = 0; k < Steps; ++k) {
      const VecF e = q - t[k][d];
      acc[k] += e * e;
    }
  }
  for (int k = 0; k < Steps; ++k) update(s, acc[k], row_mask(job, lines, rows[k]), rows[k]);
}

// Candidates rows[0..n), ascending, kSteps at a time.
inline void knn_rows(const KnnJob& job, const float* packed, const float* lines, const int* rows,
                     int n, Nearest2& s) {
  int c = 0;
  for (; c + kSteps <= n; c += kSteps) knn_step<kSteps>(job, packed, lines, rows + c, s);
  for (; c < n; ++c) knn_step<1>(job, packed, lines, rows + c, s);
}

// Whether some lane's epipolar line may pass within max_d of a train point of grid cell c: the
// line's distance to the cell's centre, less the cell's half extent along the line's normal,
// against max_d plus a slack far above float rounding (a prefilter: row_mask decides).
inline bool cell_near(const KnnJob& job, const float* lines, VecF abs_a, VecF abs_b, int c) {
  const TrainGrid& g = *job.grid;
  const VecF a = load(lines), b = load(lines + kLanes), cc = load(lines + 2 * kLanes);
  const VecF ax = a * g.cx[c], by = b * g.cy[c];
  const VecF r = ax + by + cc;
  const VecF reach = abs_a * g.hx[c] + abs_b * g.hy[c];
  const VecF size = (ax < 0 ? -ax : ax) + (by < 0 ? -by : by) + (cc < 0 ? -cc : cc) + reach;
  const VecF slack = 1.0f + 1e-5f * size;
  return any_lane(((r < 0 ? -r : r) - reach) <= job.max_d + slack);
}

// Stage 2: the two nearest train rows of every lane of one packed block, rows ascending. With
// the epipolar band, rows outside every lane's band are skipped (they are no candidate); with
// a grid of the train points, only the rows of cells the band reaches are tested, in
// ascending order (a bitmap of rows), the same candidates as testing every row.
inline void match_descriptors_knn(const KnnJob& job, const float* packed, const float* lines,
                                  Nearest2& s, KnnScratch& ks) {
  constexpr int kChunk = 64;
  s.best = s.second = VecI{} - 1;
  s.best_d2 = s.second_d2 = VecF{} + INFINITY;
  if (job.grid) {
    const TrainGrid& g = *job.grid;
    const VecF a = load(lines), b = load(lines + kLanes);
    const VecF abs_a = a < 0 ? -a : a, abs_b = b < 0 ? -b : b;
    std::fill(ks.bits.begin(), ks.bits.end(), 0);
    for (int c = 0; c + 1 < int(g.start.size()); ++c)
      if (g.start[c + 1] > g.start[c] && cell_near(job, lines, abs_a, abs_b, c))
        for (int k = g.start[c]; k < g.start[c + 1]; ++k)
          ks.bits[std::size_t(g.rows[k]) >> 6] |= std::uint64_t(1) << (g.rows[k] & 63);
    int n = 0;
    for (std::size_t w = 0; w < ks.bits.size(); ++w)
      for (std::uint64_t m = ks.bits[w]; m; m &= m - 1) {
        const int j = int(w * 64) + __builtin_ctzll(m);
        if (any_lane(row_mask(job, lines, j))) ks.rows[std::size_t(n++)] = j;
      }
    knn_rows(job, packed, lines, ks.rows.data(), n, s);
    return;
  }
  int rows[kChunk];
  for (int j0 = 0; j0 < job.nt; j0 += kChunk) {
    int n = 0;
    for (int j = j0; j < std::min(j0 + kChunk, job.nt); ++j)
      if (!job.lines || any_lane(row_mask(job, lines, j))) rows[n++] = j;
    knn_rows(job, packed, lines, rows, n, s);
  }
}

// Blocks first, first + stride, ... of the job; `scratch` holds (dim + 3) * kLanes floats.
void knn_blocks(const KnnJob& job, int first, int stride, float* scratch) {
  float* packed = scratch;
  float* lines = scratch + std::size_t(job.dim) * kLanes;
  const int blocks = (job.nq + kLanes - 1) / kLanes;
  KnnScratch ks;
  if (job.grid) {
    ks.bits.resize((std::size_t(job.nt) + 63) / 64);
    ks.rows.resize(std::size_t(job.nt));
  }
  for (int b = first; b < blocks; b += stride) {
    match_descriptors_pack(job, b, packed, lines);
    Nearest2 s;
    match_descriptors_knn(job, packed, lines, s, ks);
    for (int l = 0; l < kLanes && b * kLanes + l < job.nq; ++l) {
      const int i = job.order[b * kLanes + l];
      job.out[i] = knn_from_squared(i, s.best[l], s.second[l], s.best_d2[l], s.second_d2[l]);
    }
  }
}
