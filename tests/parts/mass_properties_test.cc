#include "parts/mass_properties.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "parts/shapes.h"
#include "tools/base/error.h"

namespace asmv::parts {
namespace {

using ::testing::HasSubstr;

// The polyhedral integrals are exact; what remains is double rounding summed over a few
// hundred tetrahedra (relative ~1e-14), so 1e-11 leaves margin without hiding a wrong term.
constexpr double kRelTolerance = 1e-11;

constexpr double kSteelDensity = 7850.0;  // kg/m^3

void ExpectMatrixNear(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& expected,
                      double scale) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(actual(i, j), expected(i, j), kRelTolerance * scale) << "entry " << i << j;
    }
  }
}

// Regular N-gon of circumradius r (the builders' inscribed polygon), angle a = 2 pi / N.
// Area: N triangles (centre, two neighbouring vertices) of area r^2 sin(a) / 2.
// Polar second moment of area about the centre: for a triangle (0, p, q),
// integral |x|^2 dA = A/6 (p.p + p.q + q.q) = (r^2 sin(a)/2)/6 * r^2 (2 + cos a), so
// J = N r^4 sin(a) (2 + cos a) / 12 (-> pi r^4 / 2 as N grows). By the N-fold symmetry
// (N >= 3) the two in-plane second moments are equal: Ix = Iy = J / 2.
struct NGon {
  double area;
  double polar_moment;
};
NGon RegularPolygon(double r, int n) {
  const double a = 2.0 * std::numbers::pi / n;
  return {0.5 * n * r * r * std::sin(a),
          n * std::pow(r, 4) * std::sin(a) * (2.0 + std::cos(a)) / 12.0};
}

// Prism of height h over a section with area A and polar moment J (centred): m = rho A h,
// Izz = rho h J, Ixx = Iyy = rho h J/2 + m h^2/12 (integral of y^2 + z^2 over the volume).
Eigen::Matrix3d PrismInertia(double density, double area, double polar_moment, double h) {
  const double m = density * area * h;
  const double ixx = density * h * polar_moment / 2.0 + m * h * h / 12.0;
  return Eigen::Vector3d(ixx, ixx, density * h * polar_moment).asDiagonal();
}

// Solid box a x b x c of mass m about its centre: Ixx = m (b^2 + c^2) / 12, and cyclic.
Eigen::Matrix3d BoxInertia(double m, double a, double b, double c) {
  return (Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 12.0)).asDiagonal();
}

TEST(MassPropertiesTest, BoxMatchesTheTextbookFormula) {
  // m = rho a b c.
  const double a = 0.2, b = 0.1, c = 0.05;
  const MassProperties props = ComputeMassProperties(MakeBox({a, b, c}), kSteelDensity);
  const double m = kSteelDensity * a * b * c;
  EXPECT_NEAR(props.volume_m3, a * b * c, kRelTolerance * a * b * c);
  EXPECT_NEAR(props.mass_kg, m, kRelTolerance * m);
  EXPECT_NEAR(props.p_PCm.norm(), 0.0, kRelTolerance * a);
  const Eigen::Matrix3d expected = BoxInertia(m, a, b, c);
  ExpectMatrixNear(props.I_Cm_P, expected, expected.norm());
}

TEST(MassPropertiesTest, MovedAndRotatedBoxCarriesItsCentreAndRotatesItsInertia) {
  // About its centre in P, a box rotated by R has inertia R I_box R^T; its centre is the
  // translation: both follow from the definitions, independently of the integration.
  const double a = 0.2, b = 0.1, c = 0.05;
  Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();
  X_PB.linear() =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  X_PB.translation() = Eigen::Vector3d(0.3, -0.2, 1.5);
  const MassProperties props =
      ComputeMassProperties(TransformMesh(X_PB, MakeBox({a, b, c})), kSteelDensity);
  const double m = kSteelDensity * a * b * c;
  const Eigen::Matrix3d I_box = BoxInertia(m, a, b, c);
  EXPECT_TRUE(props.p_PCm.isApprox(X_PB.translation(), kRelTolerance));
  ExpectMatrixNear(props.I_Cm_P, X_PB.linear() * I_box * X_PB.linear().transpose(), I_box.norm());
}

TEST(MassPropertiesTest, CylinderMatchesTheExactNGonPrism) {
  const double r = 0.03, h = 0.12;
  const int n = 64;
  const MassProperties props = ComputeMassProperties(MakeCylinder(r, h, n), kSteelDensity);
  const NGon section = RegularPolygon(r, n);
  EXPECT_NEAR(props.volume_m3, section.area * h, kRelTolerance * section.area * h);
  const Eigen::Matrix3d expected =
      PrismInertia(kSteelDensity, section.area, section.polar_moment, h);
  ExpectMatrixNear(props.I_Cm_P, expected, expected.norm());
  EXPECT_NEAR(props.p_PCm.norm(), 0.0, kRelTolerance * r);
}

TEST(MassPropertiesTest, CylinderApproachesTheRoundCylinder) {
  // The inscribed N-gon misses a fraction 1 - N sin(2 pi/N)/(2 pi) <= (2 pi/N)^2 / 6 of the
  // disc's area (Taylor bound of sin x >= x - x^3/6). Round cylinder: m = rho pi r^2 h,
  // Izz = m r^2 / 2, Ixx = m (3 r^2 + h^2) / 12.
  const double r = 0.03, h = 0.12;
  const int n = 256;
  const double kTessellationBound = std::pow(2.0 * std::numbers::pi / n, 2) / 6.0;
  const MassProperties props = ComputeMassProperties(MakeCylinder(r, h, n), kSteelDensity);
  const double m = kSteelDensity * std::numbers::pi * r * r * h;
  EXPECT_NEAR(props.mass_kg, m, kTessellationBound * m);
  EXPECT_LT(props.mass_kg, m);  // inscribed: always smaller
  // The polar moment converges with the same order; allow twice the area bound.
  EXPECT_NEAR(props.I_Cm_P(2, 2), m * r * r / 2.0, 2.0 * kTessellationBound * m * r * r / 2.0);
  EXPECT_NEAR(props.I_Cm_P(0, 0), m * (3 * r * r + h * h) / 12.0,
              2.0 * kTessellationBound * m * (3 * r * r + h * h) / 12.0);
}

TEST(MassPropertiesTest, HollowTubeIsOuterPrismMinusInnerPrism) {
  const double ri = 0.02, ro = 0.025, h = 0.1;
  const int n = 48;
  const MassProperties props = ComputeMassProperties(MakeTube(ri, ro, h, n), kSteelDensity);
  const NGon outer = RegularPolygon(ro, n), inner = RegularPolygon(ri, n);
  const double area = outer.area - inner.area;
  EXPECT_NEAR(props.volume_m3, area * h, kRelTolerance * area * h);
  const Eigen::Matrix3d expected =
      PrismInertia(kSteelDensity, area, outer.polar_moment - inner.polar_moment, h);
  ExpectMatrixNear(props.I_Cm_P, expected, expected.norm());
}

TEST(MassPropertiesTest, OffsetShaftHasItsCentreOnTheAxis) {
  // A stepped shaft: two coaxial N-gon prisms; the centre of mass is the volume-weighted
  // mean of the two prisms' centres.
  const int n = 32;
  const double r1 = 0.01, h1 = 0.06, r2 = 0.02, h2 = 0.01;
  const MassProperties props = ComputeMassProperties(
      MakeRevolvedProfile({{0, 0}, {r1, 0}, {r1, h1}, {r2, h1}, {r2, h1 + h2}, {0, h1 + h2}}, n),
      1000.0);
  const double v1 = RegularPolygon(r1, n).area * h1, v2 = RegularPolygon(r2, n).area * h2;
  const double z = (v1 * h1 / 2 + v2 * (h1 + h2 / 2)) / (v1 + v2);
  EXPECT_NEAR(props.p_PCm.z(), z, kRelTolerance * z);
  EXPECT_NEAR(props.p_PCm.head<2>().norm(), 0.0, kRelTolerance * r2);
}

TEST(MassPropertiesTest, GivenMassScalesTheInertia) {
  const TriangleMesh box = MakeBox({0.2, 0.1, 0.05});
  const MassProperties by_density = ComputeMassProperties(box, 2700.0);
  const MassProperties by_mass = ComputeMassPropertiesFromMass(box, 2.5);
  EXPECT_DOUBLE_EQ(by_mass.mass_kg, 2.5);
  EXPECT_NEAR(by_mass.volume_m3, by_density.volume_m3, 1e-18);
  ExpectMatrixNear(by_mass.I_Cm_P, by_density.I_Cm_P * (2.5 / by_density.mass_kg),
                   by_density.I_Cm_P.norm());
}

TEST(MassPropertiesTest, OpenMeshIsRefused) {
  TriangleMesh box = MakeBox({0.1, 0.1, 0.1});
  box.triangles.pop_back();
  try {
    ComputeMassProperties(box, 1000.0);
    FAIL() << "expected asmv::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("closed"));
    EXPECT_THAT(e.what(), HasSubstr("3 edges belong to one triangle"));
  }
}

TEST(MassPropertiesTest, InsideOutMeshIsRefused) {
  TriangleMesh box = MakeBox({0.1, 0.1, 0.1});
  for (Eigen::Vector3i& t : box.triangles) std::swap(t[1], t[2]);
  try {
    ComputeMassProperties(box, 1000.0);
    FAIL() << "expected asmv::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no positive volume"));
  }
}

TEST(MassPropertiesTest, ZeroVolumeIsRefused) {
  // A closed, oriented surface enclosing nothing: a triangle and its reverse.
  TriangleMesh sheet;
  sheet.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 1}};
  EXPECT_THROW(ComputeMassProperties(sheet, 1000.0), Error);
  // Flat but without duplicated faces: a box of zero height.
  TriangleMesh flat = MakeBox({0.1, 0.1, 0.1});
  for (Eigen::Vector3d& v : flat.vertices) v.z() = 0.0;
  try {
    ComputeMassProperties(flat, 1000.0);
    FAIL() << "expected asmv::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("volume"));
  }
}

TEST(MassPropertiesTest, BadDensityOrMassIsRefused) {
  const TriangleMesh box = MakeBox({0.1, 0.1, 0.1});
  EXPECT_THROW(ComputeMassProperties(box, 0.0), Error);
  EXPECT_THROW(ComputeMassProperties(box, std::nan("")), Error);
  EXPECT_THROW(ComputeMassPropertiesFromMass(box, -1.0), Error);
}

}  // namespace
}  // namespace asmv::parts
