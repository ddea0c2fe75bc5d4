// The current field against hand values, and the Gauss-Markov variation's statistics.
#include "environment/Current.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace auvplan::environment
{
namespace
{
TEST(CurrentField, StillWaterAndAUniformCurrent)
{
    const CurrentField still(CurrentSpec{});
    EXPECT_EQ(still.at(Vec3(3, 4, 10), 100.0), Vec3::Zero());
    EXPECT_DOUBLE_EQ(still.maxSpeed(), 0.0);

    CurrentSpec spec;
    spec.velocity = Vec3(0.25, 0.05, 0.0);
    const CurrentField uniform(spec);
    EXPECT_TRUE(uniform.at(Vec3(0, 0, 0), 0.0).isApprox(spec.velocity));
    EXPECT_TRUE(uniform.at(Vec3(-40, 12, 25), 3600.0).isApprox(spec.velocity));
}

TEST(CurrentField, TheProfileIsLinearBetweenItsRowsAndHeldBeyondThem)
{
    CurrentSpec spec;
    spec.velocity = Vec3(0.2, 0.0, 0.0);
    spec.profile = {{0, 1.0}, {10, 0.8}, {30, 0.5}}; // the contract's example
    const CurrentField field(spec);
    EXPECT_DOUBLE_EQ(field.profileFactor(0.0), 1.0);
    EXPECT_DOUBLE_EQ(field.profileFactor(5.0), 0.9);
    EXPECT_DOUBLE_EQ(field.profileFactor(20.0), 0.65);
    EXPECT_DOUBLE_EQ(field.profileFactor(40.0), 0.5);
    EXPECT_TRUE(field.at(Vec3(1, 2, 20), 0.0).isApprox(Vec3(0.13, 0, 0)));
}

TEST(CurrentField, TheTideVariesTheSpeedAlongTheDirectionAndWeakensWithDepth)
{
    CurrentSpec spec;
    spec.velocity = Vec3(0.3, 0.4, 0.0); // 0.5 m/s towards (0.6, 0.8, 0)
    spec.profile = {{0, 1.0}, {20, 0.5}};
    spec.tidal = TidalVariation{0.1, 100.0, 0.0};
    const CurrentField field(spec);
    EXPECT_NEAR(field.speedVariation(25.0), 0.1, 1e-12); // a quarter period
    EXPECT_NEAR(field.speedVariation(75.0), -0.1, 1e-12);
    EXPECT_TRUE(field.at(Vec3(0, 0, 0), 25.0).isApprox(Vec3(0.36, 0.48, 0.0)));  // 0.6 m/s
    EXPECT_TRUE(field.at(Vec3(0, 0, 20), 25.0).isApprox(Vec3(0.18, 0.24, 0.0))); // half of it
    EXPECT_NEAR(field.maxSpeed(), 0.6, 1e-12);
}

TEST(CurrentField, TheGaussMarkovVariationIsSeededStationaryAndCorrelatedOverTau)
{
    CurrentSpec spec;
    spec.velocity = Vec3(0.2, 0.0, 0.0);
    spec.gaussMarkov = GaussMarkovVariation{0.05, 60.0, 7};
    const CurrentField a(spec);
    const CurrentField b(spec);
    // The same seed gives the same current whatever the order of the queries.
    const double late = b.speedVariation(5000.5);
    for (double t = 0.0; t <= 5001.0; t += 0.5)
        a.speedVariation(t);
    EXPECT_DOUBLE_EQ(a.speedVariation(5000.5), late);
    EXPECT_DOUBLE_EQ(a.speedVariation(0.0), 0.0); // it starts at the mean
    spec.gaussMarkov->seed = 8;
    EXPECT_NE(CurrentField(spec).speedVariation(5000.5), late);

    // Over 200,000 s (about 3,300 correlation times): the standard deviation is sigma and the
    // correlation at lag tau is exp(-1), within what that many samples allow.
    std::vector<double> x;
    for (int k = 0; k < 200000; ++k)
        x.push_back(a.speedVariation(static_cast<double>(k)));
    double mean = 0.0;
    for (const double v : x)
        mean += v;
    mean /= static_cast<double>(x.size());
    double var = 0.0, lagged = 0.0, largest = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k)
    {
        var += (x[k] - mean) * (x[k] - mean);
        if (k + 60 < x.size())
            lagged += (x[k] - mean) * (x[k + 60] - mean);
        largest = std::max(largest, std::abs(x[k]));
    }
    var /= static_cast<double>(x.size());
    lagged /= static_cast<double>(x.size() - 60);
    EXPECT_NEAR(std::sqrt(var), 0.05, 0.005);
    EXPECT_NEAR(lagged / var, std::exp(-1.0), 0.08);
    EXPECT_NEAR(mean, 0.0, 0.01);
    EXPECT_LE(largest, 3.0 * 0.05 + 1e-12); // clamped to 3 sigma
    EXPECT_NEAR(a.maxSpeed(), 0.2 + 0.15, 1e-12);
}

TEST(CurrentField, BadSpecsAreRefusedWithReasons)
{
    CurrentSpec noDirection;
    noDirection.tidal = TidalVariation{0.1, 100.0, 0.0};
    EXPECT_NE(noDirection.validate().find("tidal needs a non-zero velocity"), std::string::npos);
    EXPECT_THROW(CurrentField{noDirection}, std::invalid_argument);

    CurrentSpec profile;
    profile.velocity = Vec3(0.1, 0, 0);
    profile.profile = {{0, 1.0}, {0, 0.5}, {5, -1.0}};
    const std::string why = profile.validate();
    EXPECT_NE(why.find("row 1: depths must increase"), std::string::npos) << why;
    EXPECT_NE(why.find("row 2: factor must be finite and >= 0"), std::string::npos) << why;

    CurrentSpec gm;
    gm.velocity = Vec3(0.1, 0, 0);
    gm.gaussMarkov = GaussMarkovVariation{-0.1, 0.0, 1};
    EXPECT_NE(gm.validate().find("gauss_markov.sigma"), std::string::npos);
    EXPECT_NE(gm.validate().find("gauss_markov.tau_s"), std::string::npos);
}
} // namespace
} // namespace auvplan::environment
