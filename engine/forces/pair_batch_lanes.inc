// The batched pair kernel, written once for a vector V of kLanes doubles.
// pair_batch_simd.hpp includes this file once per instruction set, inside a
// namespace that first defines V, its mask M, kLanes, the primitives below
// and SOILUNIT_LANES_INLINE / SOILUNIT_LANES_TARGET (the function attributes
// naming that instruction set). No include guard: that is the point.
//
// What each namespace provides: Batch (BatchOf<kLanes>), split_block (step 1
// of a block: apart or touching), and the primitives splat, vsqrt, vabs, select(M, a, b),
// both(M, M), greater, less, equal (ordered: false for NaN), not_equal
// (unordered: true for NaN), as the scalar operators are; lane_bits(M) (bit l
// set for lane l), load, store, lanes_of(column, index),
// strided_lanes(base, stride, offset, index), field_lanes(constants, field)
// and velocity_lanes(vel, index).

/// contact::rotate_into_plane, kLanes lanes.
SOILUNIT_LANES_INLINE void rotate_into_plane(V& hx, V& hy, V& hz, V nx, V ny, V nz) {
  const V zero = splat(0.0);
  const V before2 = hx * hx + hy * hy + hz * hz;
  const V dot = hx * nx + hy * ny + hz * nz;
  const V px = hx - dot * nx, py = hy - dot * ny, pz = hz - dot * nz;
  const V after2 = px * px + py * py + pz * pz;
  const V scale = vsqrt(before2 / after2);
  const M unchanged = equal(before2, zero), unscaled = equal(after2, zero);
  hx = select(unchanged, hx, select(unscaled, px, px * scale));
  hy = select(unchanged, hy, select(unscaled, py, py * scale));
  hz = select(unchanged, hz, select(unscaled, pz, pz * scale));
}

/// Scales (x, y, z) down to length `limit` where it is longer (the Coulomb
/// cap of contact::tangential_force and contact::rolling_torque, same
/// operations); returns the lanes that were capped.
SOILUNIT_LANES_INLINE M cap_length(V limit, V& x, V& y, V& z) {
  const V zero = splat(0.0);
  const V length2 = x * x + y * y + z * z;
  const M capped = greater(length2, limit * limit);
  const V scale = select(greater(length2, zero), limit / vsqrt(length2), zero);
  x = select(capped, x * scale, x);
  y = select(capped, y * scale, y);
  z = select(capped, z * scale, z);
  return capped;
}

/// contact::tangential_force, kLanes lanes.
SOILUNIT_LANES_INLINE void tangential_force(V k_T, V c_T, V limit_N, V& sx, V& sy, V& sz, V vtx, V vty, V vtz, V& fx,
                                            V& fy, V& fz) {
  const V zero = splat(0.0);
  fx = -k_T * sx - c_T * vtx;
  fy = -k_T * sy - c_T * vty;
  fz = -k_T * sz - c_T * vtz;
  const M sliding = cap_length(limit_N, fx, fy, fz);
  const M reset = both(sliding, greater(k_T, zero));
  sx = select(reset, -(fx + c_T * vtx) / k_T, sx);
  sy = select(reset, -(fy + c_T * vty) / k_T, sy);
  sz = select(reset, -(fz + c_T * vtz) / k_T, sz);
}

/// contact::rolling_torque, kLanes lanes.
SOILUNIT_LANES_INLINE void rolling_torque(V k_T, V r_eff_m, V limit_Nm, V& ax, V& ay, V& az, V& mx, V& my, V& mz) {
  const V zero = splat(0.0);
  const V k_roll = k_T * r_eff_m * r_eff_m;
  mx = -k_roll * ax;
  my = -k_roll * ay;
  mz = -k_roll * az;
  const M slipping = cap_length(limit_Nm, mx, my, mz);
  const M reset = both(slipping, greater(k_roll, zero));
  ax = select(reset, -mx / k_roll, ax);
  ay = select(reset, -my / k_roll, ay);
  az = select(reset, -mz / k_roll, az);
}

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

/// contact::dashpot, kLanes lanes: two_damp sqrt(m_eff k). Lanes without
/// damping skip nothing, but a vector whose lanes all have none skips the
/// square root (0 times a finite root is the same +0).
SOILUNIT_LANES_INLINE V dashpot(V two_damp, V m_eff, V stiffness) {
  if (lane_bits(not_equal(two_damp, splat(0.0))) == 0) return splat(0.0);
  return two_damp * vsqrt(m_eff * stiffness);
}

/// Evaluates the touching candidates b[t .. t+kLanes) (the scalar
/// pair_kernel's touching branch, Capillary = Hertz = false), stores their
/// history and contact state, and leaves their results in b.
template <bool Rolling, bool Affine>
SOILUNIT_LANES_INLINE void touching_lanes(const PairView& v, const PairColumns& pc, Batch& b, std::uint32_t t,
                                          std::uint32_t lanes) {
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

  const V r = vsqrt(r2);
  const V inv_r = splat(1.0) / r;
  const V nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
  const V delta = sum - r;
  const V arm_i = ri - splat(0.5) * delta, arm_j = rj - splat(0.5) * delta;

  V vrx = c.vx - a.vx, vry = c.vy - a.vy, vrz = c.vz - a.vz;
  if constexpr (Affine) {
    // Eigen's 3x3 product, row by row in the same order: (g0 dx + g1 dy) + g2 dz.
    const Mat3& g = v.velocity_gradient;
    vrx += splat(g(0, 0)) * dx + splat(g(0, 1)) * dy + splat(g(0, 2)) * dz;
    vry += splat(g(1, 0)) * dx + splat(g(1, 1)) * dy + splat(g(1, 2)) * dz;
    vrz += splat(g(2, 0)) * dx + splat(g(2, 1)) * dy + splat(g(2, 2)) * dz;
  }
  const V sx = arm_i * a.wx + arm_j * c.wx;
  const V sy = arm_i * a.wy + arm_j * c.wy;
  const V sz = arm_i * a.wz + arm_j * c.wz;
  const V vcx = vrx - (sy * nz - sz * ny);
  const V vcy = vry - (sz * nx - sx * nz);
  const V vcz = vrz - (sx * ny - sy * nx);
  const V vn = vrx * nx + vry * ny + vrz * nz;
  const V vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;

  // The linear law's constants (the scalar kernel's, same operations): k_N
  // from the bulk radii K R, m_eff where a particle moves (dead lanes are
  // computed and discarded).
  const V k_n = select(greater(pair.norm_k_factor, zero),
                       pair.norm_k_factor * a.bulk_radius * c.bulk_radius / (a.bulk_radius + c.bulk_radius),
                       pair.absolute_kn);
  const V m_eff = select(greater(inv_mass_sum, zero), splat(1.0) / inv_mass_sum, zero);
  const V c_n = dashpot(pair.two_ndamp, m_eff, k_n);
  V f_n = k_n * delta + c_n * -vn;
  if (v.clamp) f_n = select(less(f_n, zero), zero, f_n);
  const V k_t = pair.shear_k * k_n;
  const V c_t = dashpot(pair.two_tdamp, m_eff, k_t);

  V shx = lanes_of(pc.shear_x, k), shy = lanes_of(pc.shear_y, k), shz = lanes_of(pc.shear_z, k);
  rotate_into_plane(shx, shy, shz, nx, ny, nz);
  const V dt = splat(v.dt);
  shx += vtx * dt, shy += vty * dt, shz += vtz * dt;
  V ftx, fty, ftz;
  tangential_force(k_t, c_t, pair.mu * vabs(f_n), shx, shy, shz, vtx, vty, vtz, ftx, fty, ftz);

  const V fx = f_n * nx + ftx, fy = f_n * ny + fty, fz = f_n * nz + ftz;
  const V cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
  V tix = -arm_i * cx, tiy = -arm_i * cy, tiz = -arm_i * cz;
  V tjx = -arm_j * cx, tjy = -arm_j * cy, tjz = -arm_j * cz;

  V ax = zero, ay = zero, az = zero;
  int rolling_lanes = 0;
  if constexpr (Rolling) {
    const M rolls = greater(pair.mu_rolling, zero);
    rolling_lanes = lane_bits(rolls);
    V wrx = a.wx - c.wx, wry = a.wy - c.wy, wrz = a.wz - c.wz;
    const V wn = wrx * nx + wry * ny + wrz * nz;
    wrx -= wn * nx, wry -= wn * ny, wrz -= wn * nz;
    ax = lanes_of(pc.roll_x, k), ay = lanes_of(pc.roll_y, k), az = lanes_of(pc.roll_z, k);
    rotate_into_plane(ax, ay, az, nx, ny, nz);
    ax += wrx * dt, ay += wry * dt, az += wrz * dt;
    const V r_eff = ri * rj / sum;
    V mx, my, mz;
    rolling_torque(k_t, r_eff, pair.mu_rolling * vabs(f_n) * r_eff, ax, ay, az, mx, my, mz);
    tix = select(rolls, tix + mx, tix), tiy = select(rolls, tiy + my, tiy), tiz = select(rolls, tiz + mz, tiz);
    tjx = select(rolls, tjx - mx, tjx), tjy = select(rolls, tjy - my, tjy), tjz = select(rolls, tjz - mz, tjz);
  }

  store(b.fx + t, fx), store(b.fy + t, fy), store(b.fz + t, fz);
  store(b.tix + t, tix), store(b.tiy + t, tiy), store(b.tiz + t, tiz);
  store(b.tjx + t, tjx), store(b.tjy + t, tjy), store(b.tjz + t, tjz);
  store(b.k_n + t, k_n), store(b.c_n + t, c_n);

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
      touching_lanes<Rolling, Affine>(v, pc, b, t, std::min<std::uint32_t>(kLanes, count - t));
    // 3. Sums in ascending pair order, as the scalar loop adds them.
    for (std::uint32_t t = 0; t < count; ++t) {
      if (!b.live[t]) continue;
      if (b.i[t] != owner) {  // owner and the particles up to b.i[t] without a live pair are done
        finish_particle(out, owner, sfx, sfy, sfz, stx, sty, stz);
        for (Index q = owner + 1; q < b.i[t]; ++q) finish_particle(out, q, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        owner = b.i[t];
        sfx = sfy = sfz = stx = sty = stz = 0;
      }
      sfx -= b.fx[t], sfy -= b.fy[t], sfz -= b.fz[t];
      stx += b.tix[t], sty += b.tiy[t], stz += b.tiz[t];
      put_j_side(out, b.k[t], b.j[t], b.fx[t], b.fy[t], b.fz[t], b.tjx[t], b.tjy[t], b.tjz[t], b.k_n[t], b.c_n[t]);
    }
  }
  finish_particle(out, owner, sfx, sfy, sfz, stx, sty, stz);
  for (std::ptrdiff_t q = std::ptrdiff_t(owner) + 1; q < i_end; ++q) finish_particle(out, q, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
}
