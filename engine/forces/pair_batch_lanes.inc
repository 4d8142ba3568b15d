// The batched pair kernel, written once for a vector V of kLanes doubles.
// pair_batch_simd.hpp includes this file once per instruction set, inside a
// namespace that first defines V, its mask M, kLanes, the primitives listed
// below and SOILUNIT_LANES_INLINE / SOILUNIT_LANES_TARGET (the function
// attributes naming that instruction set). No include guard: that is the point.
//
// What each namespace provides: Batch (BatchOf<kLanes>), split_block (step 1
// of a block: apart or touching), the contact law (contact/law.inc, included
// just before this file) with its primitives, and lane_bits(M) (bit l set for
// lane l), load, store, lanes_of(column, index), strided_lanes(base, stride,
// offset, index), field_lanes(constants, field) and velocity_lanes(vel, index).

/// Pair constants of kLanes lanes from the species table. One species: the
/// same entry for every pair, without loading the partners' species (one
/// cache line less per partner).
struct ConstantLanes {
  V norm_k_factor, absolute_kn, shear_k, two_ndamp, two_tdamp, mu, mu_rolling;
};
SOILUNIT_LANES_INLINE ConstantLanes constant_lanes(const PairView& v, const Index* i, const Index* j) {
  if (v.species_count == 1) {
    const PairConstants& c = *v.table;
    return {splat(c.norm_k_factor), splat(c.absolute_kn_N_m), splat(c.shear_k), splat(c.two_ndamp),
            splat(c.two_tdamp),     splat(c.mu),              splat(c.mu_rolling)};
  }
  const PairConstants* c[kLanes];
  for (int l = 0; l < kLanes; ++l) c[l] = &v.table[v.species[i[l]] * v.species_count + v.species[j[l]]];
  return {field_lanes(c, &PairConstants::norm_k_factor), field_lanes(c, &PairConstants::absolute_kn_N_m),
          field_lanes(c, &PairConstants::shear_k),       field_lanes(c, &PairConstants::two_ndamp),
          field_lanes(c, &PairConstants::two_tdamp),     field_lanes(c, &PairConstants::mu),
          field_lanes(c, &PairConstants::mu_rolling)};
}

/// Evaluates the touching candidates b[t .. t+kLanes) (the scalar
/// pair_kernel's touching branch, Capillary = Hertz = false), stores their
/// history and contact state, and leaves their results in b.
template <bool Rolling, bool Affine>
SOILUNIT_LANES_INLINE void touching_lanes(const PairView& v, const PairColumns& pc, Batch& b, std::uint32_t t,
                                          std::uint32_t lanes, bool servo) {
  const std::uint32_t* k = b.k + t;
  const Index* i = b.i + t;
  const Index* j = b.j + t;
  const V zero = splat(0.0);
  const V dx = load(b.dx + t), dy = load(b.dy + t), dz = load(b.dz + t);
  const V r2 = load(b.r2 + t);
  const V ri = strided_lanes(v.pos, kPosStride, 3, i), rj = strided_lanes(v.pos, kPosStride, 3, j);
  const V sum = ri + rj;
  const VelocityLanes a = velocity_lanes(v.vel, i), c = velocity_lanes(v.vel, j);
  const V inv_mass_sum = a.inv_mass + c.inv_mass;
  const ConstantLanes pair = constant_lanes(v, i, j);

  const PairKinematics kin = pair_kinematics<Affine>(dx, dy, dz, r2, ri, rj, a.vx, a.vy, a.vz, a.wx, a.wy, a.wz, c.vx,
                                                     c.vy, c.vz, c.wx, c.wy, c.wz, v.velocity_gradient);
  const V nx = kin.nx, ny = kin.ny, nz = kin.nz;

  // m_eff where a particle moves (dead lanes are computed and discarded).
  const V m_eff = select(greater(inv_mass_sum, zero), splat(1.0) / inv_mass_sum, zero);
  const NormalResult normal = linear_normal(pair.norm_k_factor, pair.absolute_kn, pair.shear_k, pair.two_ndamp,
                                            pair.two_tdamp, a.bulk_radius, c.bulk_radius, m_eff, kin.delta, kin.vn,
                                            v.clamp);

  V shx = lanes_of(pc.shear_x, k), shy = lanes_of(pc.shear_y, k), shz = lanes_of(pc.shear_z, k);
  const V dt = splat(v.dt);
  V ftx, fty, ftz;
  tangential_step(normal, pair.mu, shx, shy, shz, nx, ny, nz, kin.vtx, kin.vty, kin.vtz, dt, ftx, fty, ftz);

  const V fx = normal.f_n * nx + ftx, fy = normal.f_n * ny + fty, fz = normal.f_n * nz + ftz;
  const V cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
  V tix = -kin.arm_i * cx, tiy = -kin.arm_i * cy, tiz = -kin.arm_i * cz;
  V tjx = -kin.arm_j * cx, tjy = -kin.arm_j * cy, tjz = -kin.arm_j * cz;

  V ax = zero, ay = zero, az = zero;
  int rolling_lanes = 0;
  if constexpr (Rolling) {
    const M rolls = greater(pair.mu_rolling, zero);
    rolling_lanes = lane_bits(rolls);
    V wx, wy, wz;
    pair_rolling_velocity(a.wx, a.wy, a.wz, c.wx, c.wy, c.wz, nx, ny, nz, wx, wy, wz);
    ax = lanes_of(pc.roll_x, k), ay = lanes_of(pc.roll_y, k), az = lanes_of(pc.roll_z, k);
    V mx, my, mz;
    rolling_step(normal, pair.mu_rolling, ri * rj / sum, ax, ay, az, nx, ny, nz, wx, wy, wz, dt, mx, my, mz);
    tix = select(rolls, tix + mx, tix), tiy = select(rolls, tiy + my, tiy), tiz = select(rolls, tiz + mz, tiz);
    tjx = select(rolls, tjx - mx, tjx), tjy = select(rolls, tjy - my, tjy), tjz = select(rolls, tjz - mz, tjz);
  }

  store(b.fx + t, fx), store(b.fy + t, fy), store(b.fz + t, fz);
  store(b.tix + t, tix), store(b.tiy + t, tiy), store(b.tiz + t, tiz);
  store(b.tjx + t, tjx), store(b.tjy + t, tjy), store(b.tjz + t, tjz);
  store(b.k_n + t, normal.k_n), store(b.c_n + t, normal.c_n);
  if (servo) {
    V term[kServoColumns];
    servo_terms(dx, dy, dz, r2, fx, fy, fz, normal.k_n, normal.c_n, term);
    for (int c = 0; c < kServoColumns; ++c) store(b.servo[c] + t, term[c]);
  }

  // History and state, lane by lane; a pair of two fixed particles is apart
  // (the scalar kernel's apart_kernel: history cleared if it touched).
  const int live = lane_bits(not_equal(inv_mass_sum, zero));
  for (std::uint32_t l = 0; l < lanes; ++l) {
    const std::uint32_t q = k[l];
    if (live >> l & 1) {
      pc.shear_x[q] = shx[l], pc.shear_y[q] = shy[l], pc.shear_z[q] = shz[l];
      if constexpr (Rolling)
        if (rolling_lanes >> l & 1) pc.roll_x[q] = ax[l], pc.roll_y[q] = ay[l], pc.roll_z[q] = az[l];
      pc.touching[q] = kTouching;
      b.live[t + l] = 1;
    } else {
      if (pc.touching[q] == kTouching) {
        pc.shear_x[q] = pc.shear_y[q] = pc.shear_z[q] = 0.0;
        if constexpr (Rolling) pc.roll_x[q] = pc.roll_y[q] = pc.roll_z[q] = 0.0;
      }
      pc.touching[q] = kApart;
      b.live[t + l] = 0;
    }
  }
}

/// Asks for the cache lines of the candidates [k_begin, k_end) (the next
/// block): their pair columns and, to write, their history. The partners'
/// records are prefetched candidate by candidate in the split; these columns
/// are streams the hardware prefetcher should cover, yet a profile at 80,000
/// spheres put about half of the kernel's extra time over 20,000 on the loads
/// of the history and image columns (measured in commit 59ef1a0).
template <bool Rolling>
SOILUNIT_LANES_INLINE void prefetch_block_columns(const PairColumns& pc, std::uint32_t k_begin, std::uint32_t k_end) {
  constexpr std::uint32_t kDoublesPerLine = 8, kIndicesPerLine = 16, kBytesPerLine = 64;
  for (std::uint32_t k = k_begin; k < k_end; k += kDoublesPerLine) {
    __builtin_prefetch(pc.shear_x + k, 1), __builtin_prefetch(pc.shear_y + k, 1), __builtin_prefetch(pc.shear_z + k, 1);
    if constexpr (Rolling) {
      __builtin_prefetch(pc.roll_x + k, 1), __builtin_prefetch(pc.roll_y + k, 1), __builtin_prefetch(pc.roll_z + k, 1);
    }
  }
  for (std::uint32_t k = k_begin; k < k_end; k += kIndicesPerLine) __builtin_prefetch(pc.i + k), __builtin_prefetch(pc.j + k);
  for (std::uint32_t k = k_begin; k < k_end; k += kBytesPerLine) {
    __builtin_prefetch(pc.image + k), __builtin_prefetch(pc.touching + k, 1);
  }
}

/// The pairs of owners [i_begin, i_end): adds or stores the j-side results
/// and finishes every particle of the range in ascending order (ForceSink),
/// as the scalar owner loop does.
template <bool Rolling, bool Affine>
SOILUNIT_LANES_TARGET void owner_range(const PairView& v, const PairColumns& pc, const ForceSink& out,
                                       std::ptrdiff_t i_begin, std::ptrdiff_t i_end) {
  if (i_begin >= i_end) return;
  Batch b;
  Index owner = Index(i_begin);  // the first particle not yet finished
  double sfx = 0, sfy = 0, sfz = 0, stx = 0, sty = 0, stz = 0;  // owner's i side, ascending pairs
  const bool servo = out.servo_sums != nullptr;
  double servo_sums[kServoColumns] = {};  // owner's servo terms, ascending pairs
  constexpr double kNoServoTerms[kServoColumns] = {};
  const std::uint32_t k_end = out.owner_offsets[i_end];
  for (std::uint32_t k_block = out.owner_offsets[i_begin]; k_block < k_end; k_block += kBatchPairs) {
    const std::uint32_t k_stop = std::min(k_end, k_block + kBatchPairs);
    prefetch_block_columns<Rolling>(pc, k_stop, std::min(k_end, k_stop + kBatchPairs));
    // 1. Apart or touching, from the position records alone.
    const std::uint32_t count = split_block<Rolling>(v, pc, out, b, k_block, k_stop);
    // 2. The touching ones, kLanes at a time; the last vector is padded with
    //    copies of the last candidate (computed, never stored).
    for (std::uint32_t pad = count; pad % kLanes != 0; ++pad) {
      b.k[pad] = b.k[count - 1], b.i[pad] = b.i[count - 1], b.j[pad] = b.j[count - 1];
      b.dx[pad] = b.dx[count - 1], b.dy[pad] = b.dy[count - 1], b.dz[pad] = b.dz[count - 1];
      b.r2[pad] = b.r2[count - 1];
    }
    for (std::uint32_t t = 0; t < count; t += kLanes)
      touching_lanes<Rolling, Affine>(v, pc, b, t, std::min<std::uint32_t>(kLanes, count - t), servo);
    // 3. Sums in ascending pair order, as the scalar loop adds them.
    for (std::uint32_t t = 0; t < count; ++t) {
      if (!b.live[t]) continue;
      if (b.i[t] != owner) {  // owner and the particles up to b.i[t] without a live pair are done
        finish_particle(out, owner, sfx, sfy, sfz, stx, sty, stz);
        finish_servo_sums(out, owner, servo_sums);
        for (Index q = owner + 1; q < b.i[t]; ++q) {
          finish_particle(out, q, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
          finish_servo_sums(out, q, kNoServoTerms);
        }
        owner = b.i[t];
        sfx = sfy = sfz = stx = sty = stz = 0;
        for (double& c : servo_sums) c = 0;
      }
      if (servo)
        for (int c = 0; c < kServoColumns; ++c) servo_sums[c] += b.servo[c][t];
      sfx -= b.fx[t], sfy -= b.fy[t], sfz -= b.fz[t];
      stx += b.tix[t], sty += b.tiy[t], stz += b.tiz[t];
      put_j_side(out, b.k[t], b.j[t], b.fx[t], b.fy[t], b.fz[t], b.tjx[t], b.tjy[t], b.tjz[t], b.k_n[t], b.c_n[t]);
    }
  }
  finish_particle(out, owner, sfx, sfy, sfz, stx, sty, stz);
  finish_servo_sums(out, owner, servo_sums);
  for (std::ptrdiff_t q = std::ptrdiff_t(owner) + 1; q < i_end; ++q) {
    finish_particle(out, q, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    finish_servo_sums(out, q, kNoServoTerms);
  }
}
