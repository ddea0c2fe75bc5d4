#include "global/OmplRandomSession.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <string>

namespace auvplan::global
{
namespace
{
std::mutex &omplRandomnessMutex()
{
    static std::mutex mutex;
    return mutex;
}

/// splitmix64: a full-period 64-bit mixer (Steele, Lea, Flood 2014).
std::uint64_t splitMix64(std::uint64_t &state)
{
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

std::uint32_t toOmplSeed(std::uint64_t value)
{
    const auto seed = static_cast<std::uint32_t>(value & 0x7FFFFFFFull);
    return seed == 0 ? 1u : seed;
}

/// Forwards OMPL's messages, except the error every per-plan reseed logs by design.
class ReseedTolerantOutputHandler : public ompl::msg::OutputHandler
{
public:
    explicit ReseedTolerantOutputHandler(ompl::msg::OutputHandler *next)
      : next_(next)
    {
    }

    void log(const std::string &text, ompl::msg::LogLevel level, const char *filename, int line) override
    {
        if (text.find("Random number generation already started") != std::string::npos)
            return;
        if (next_)
            next_->log(text, level, filename, line);
    }

private:
    ompl::msg::OutputHandler *next_;
};
} // namespace

OmplRandomSession::OmplRandomSession(std::uint64_t seed)
  : lock_(omplRandomnessMutex())
  , state_(seed)
{
    quietOmplConsole();
    ompl::RNG::setSeed(omplSeed(seed));
}

std::uint32_t OmplRandomSession::samplerSeed()
{
    return toOmplSeed(splitMix64(state_));
}

std::uint32_t OmplRandomSession::omplSeed(std::uint64_t seed)
{
    std::uint64_t state = seed ^ 0x5DEECE66Dull;
    return toOmplSeed(splitMix64(state));
}

void quietOmplConsole()
{
    static std::once_flag once;
    std::call_once(once,
                   []
                   {
                       static ReseedTolerantOutputHandler handler(ompl::msg::getOutputHandler());
                       ompl::msg::useOutputHandler(&handler);
                       if (ompl::msg::getLogLevel() < ompl::msg::LOG_WARN)
                           ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
                   });
}

} // namespace auvplan::global
