// Real orthonormal spherical harmonics for shaders: the SAME convention as
// engine/sh/basis.h (the CPU reference, evalSh), so coefficients computed on
// either side can be evaluated on the other.
//
//   no Condon–Shortley phase; index of (l, m) is l(l+1)+m;
//   y_{1,-1} = c·y, y_{1,0} = c·z, y_{1,1} = c·x with c = sqrt(3/(4π));
//   y_{l,m>0} ∝ cos(mφ), y_{l,-m} ∝ sin(mφ); directions in the local tile
//   frame (z = normal, φ from +x towards +y).
//
// Evaluation uses the Cartesian recurrences of basis.cpp (no trigonometry, so
// it is exact at the poles): (x + iy)^m gives sin^m θ·(cos mφ, sin mφ), and
// P̃_l^m = P_l^m / sin^m θ follows
//   P̃_m^m = (2m−1)!!,  P̃_{m+1}^m = (2m+1) z P̃_m^m,
//   (l−m) P̃_l^m = (2l−1) z P̃_{l−1}^m − (l+m−1) P̃_{l−2}^m.
// Single precision: relative error ~1e-6 for bands <= 8.
//
// Include with GL_GOOGLE_include_directive; this file has no main().
#ifndef SH_BASIS_GLSL
#define SH_BASIS_GLSL

#define SH_MAX_BANDS 8
#define SH_MAX_COEFFS 64

// K_l^m = sqrt((2l+1)/(4π) (l−m)!/(l+m)!), times √2 for m > 0, at the
// triangular index l(l+1)/2 + m (0 <= m <= l < SH_MAX_BANDS). Generated in
// double precision and rounded to 10 significant digits.
const float kShNormalisation[36] = float[36](
    2.820947918e-01,  // l = 0
    4.886025119e-01, 4.886025119e-01,  // l = 1
    6.307831305e-01, 3.641828102e-01, 1.820914051e-01,  // l = 2
    7.463526652e-01, 3.046971996e-01, 9.635371475e-02, 3.933623933e-02,  // l = 3
    8.462843753e-01, 2.676186174e-01, 6.307831305e-02, 1.685838828e-02, 5.960340338e-03,  // l = 4
    9.356025796e-01, 2.415715473e-01, 4.565273129e-02, 9.318824751e-03, 2.196468058e-03,
    6.945841871e-04,  // l = 5
    1.017107236e+00, 2.219509952e-01, 3.509353370e-02, 5.848922283e-03, 1.067862224e-03,
    2.276689911e-04, 6.572237664e-05,  // l = 6
    1.092548431e+00, 2.064722459e-01, 2.809731381e-02, 3.973560225e-03, 5.990367431e-04,
    9.983945719e-05, 1.958012848e-05, 5.233009454e-06  // l = 7
);

int shIndex(int l, int m) { return l * (l + 1) + m; }

// Evaluates y[0 .. bands²) at dir (any non-zero vector; it is normalised; a
// zero vector evaluates at +z). bands is clamped to [0, SH_MAX_BANDS]; entries
// from bands² on are set to 0 so the whole array is defined.
void shEval(int bands, vec3 dir, out float y[SH_MAX_COEFFS]) {
  bands = clamp(bands, 0, SH_MAX_BANDS);
  for (int i = bands * bands; i < SH_MAX_COEFFS; ++i) y[i] = 0.0;

  float len = length(dir);
  vec3 d = len > 0.0 ? dir / len : vec3(0.0, 0.0, 1.0);
  float x = d.x, yy = d.y, z = d.z;

  float cm = 1.0;   // Re (x + iy)^m
  float sm = 0.0;   // Im (x + iy)^m
  float pmm = 1.0;  // (2m−1)!!
  for (int m = 0; m < bands; ++m) {
    if (m > 0) {
      float c = cm * x - sm * yy;
      sm = cm * yy + sm * x;
      cm = c;
      pmm *= float(2 * m - 1);
    }
    float p0 = pmm;                          // P̃_{l−2}^m
    float p1 = z * float(2 * m + 1) * pmm;  // P̃_{l−1}^m
    for (int l = m; l < bands; ++l) {
      float p;
      if (l == m) {
        p = pmm;
      } else if (l == m + 1) {
        p = p1;
      } else {
        p = (float(2 * l - 1) * z * p1 - float(l + m - 1) * p0) / float(l - m);
        p0 = p1;
        p1 = p;
      }
      float kp = kShNormalisation[l * (l + 1) / 2 + m] * p;
      if (m == 0) {
        y[shIndex(l, 0)] = kp;
      } else {
        y[shIndex(l, m)] = kp * cm;
        y[shIndex(l, -m)] = kp * sm;
      }
    }
  }
}

// In-place rotation of the coefficients of f about z by angleRad (x towards
// y), giving the coefficients of g(s) = f(Rz(angle)ᵀ s), as shRotationZ in
// engine/sh/rotation.h: each pair (a, b) = (c_{l,m}, c_{l,−m}) becomes
// (a cos mα − b sin mα, a sin mα + b cos mα).
void shRotateZ(int bands, float angleRad, inout float c[SH_MAX_COEFFS]) {
  bands = clamp(bands, 0, SH_MAX_BANDS);
  float c1 = cos(angleRad), s1 = sin(angleRad);
  float cm = 1.0, sm = 0.0;  // cos mα, sin mα by angle addition
  for (int m = 1; m < bands; ++m) {
    float t = cm * c1 - sm * s1;
    sm = sm * c1 + cm * s1;
    cm = t;
    for (int l = m; l < bands; ++l) {
      int ic = shIndex(l, m), is = shIndex(l, -m);
      float a = c[ic], b = c[is];
      c[ic] = a * cm - b * sm;
      c[is] = a * sm + b * cm;
    }
  }
}

// Rotation by quarterTurns·90° about z, exact (swaps and sign flips only), as
// shRotationZQuarterTurns. Tile rotations use this one.
void shRotateZQuarterTurns(int bands, int quarterTurns, inout float c[SH_MAX_COEFFS]) {
  bands = clamp(bands, 0, SH_MAX_BANDS);
  int q = ((quarterTurns % 4) + 4) % 4;
  for (int m = 1; m < bands; ++m) {
    int r = (m * q) % 4;  // mα = r·90°
    float cm = r == 0 ? 1.0 : (r == 2 ? -1.0 : 0.0);
    float sm = r == 1 ? 1.0 : (r == 3 ? -1.0 : 0.0);
    for (int l = m; l < bands; ++l) {
      int ic = shIndex(l, m), is = shIndex(l, -m);
      float a = c[ic], b = c[is];
      c[ic] = a * cm - b * sm;
      c[is] = a * sm + b * cm;
    }
  }
}

#endif  // SH_BASIS_GLSL
