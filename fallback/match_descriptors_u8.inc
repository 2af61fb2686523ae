// match_descriptors (CPU, AVX2) for byte-valued descriptors (every value an integer in 0..255,
// SIFT's own quantisation): included by match_descriptors.cpp in its AVX2 namespace after
// match_descriptors_simd.inc. Each 32-bit lane holds two dimensions of its query as int16;
// (q - t) is exact in int16 and vpmaddwd sums the two squares into int32. A squared distance
// is an integer of at most 256 * 255^2 < 2^24, which the float path also sums exactly (every
// partial sum is an integer below 2^24) whatever the order: both give the same floats, so the
// results are the float path's and the OpenCL kernel's.
static_assert(kLanes == 8, "the integer path packs 8 queries per 256-bit vector");

// Squared distances of a packed block (packed[p * kLanes + l]: dimensions 2p and 2p + 1 of
// lane l) to Steps train rows (job.train_pairs, job.pairs int32 a row, the same packing).
struct ByteDistances {
  const KnnJob& job;
  const std::int32_t* packed;
  template <int Steps>
  void squared(const int* rows, VecF* d2) const {
    const std::int32_t* t[Steps];
    __m256i acc[Steps];
    for (int k = 0; k < Steps; ++k) {
      t[k] = job.train_pairs + std::size_t(rows[k]) * std::size_t(job.pairs);
      acc[k] = _mm256_setzero_si256();
    }
    for (int p = 0; p < job.pairs; ++p) {
      const __m256i q = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(packed + p * kLanes));
      for (int k = 0; k < Steps; ++k) {
        const __m256i e = _mm256_sub_epi16(q, _mm256_set1_epi32(t[k][p]));
        acc[k] = _mm256_add_epi32(acc[k], _mm256_madd_epi16(e, e));
      }
    }
    for (int k = 0; k < Steps; ++k) {
      const __m256 f = _mm256_cvtepi32_ps(acc[k]);
      std::memcpy(&d2[k], &f, sizeof f);
    }
  }
};

// Query rows of block b -> packed (pairs * kLanes int32), zeros past the last row.
inline void match_descriptors_pack_bytes(const KnnJob& job, int b, std::int32_t* packed) {
  for (int l = 0; l < kLanes; ++l) {
    const int i = b * kLanes + l;
    const float* row = i < job.nq ? job.query->ptr<float>(job.order[i]) : nullptr;
    for (int p = 0; p < job.pairs; ++p)
      packed[p * kLanes + l] = row ? byte_pair(row, 2 * p, job.dim) : 0;
  }
}

// The byte path; `packed` holds job.pairs * kLanes int32, `lines` 3 * kLanes floats.
void knn_blocks_bytes(const KnnJob& job, int first, int stride, std::int32_t* packed,
                      float* lines) {
  const ByteDistances dist{job, packed};
  knn_blocks_with(
      job, first, stride, lines, [&](int b) { match_descriptors_pack_bytes(job, b, packed); },
      dist);
}
