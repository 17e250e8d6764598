// Refused in part: a library whose factory carries two fixtures of one name.
// The first registers; the second is refused, naming both indices.
#include <vfix/sdk.hpp>

namespace {

template <int N>
class Twin final : public vfix::sdk::Fixture {
 public:
  static constexpr const char* kName = "twin";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "One of two fixtures of the same name.";
  static constexpr auto kParams = vfix::sdk::schema();
  using vfix::sdk::Fixture::Fixture;
  uint32_t evaluate(const vfix::sdk::FixtureInput&, vfix::sdk::Elements) override { return 0; }
  vfix_fixture_info info() const override { return vfix::sdk::fixture_info(0, 0, 0, 0); }
};

}  // namespace

VFIX_PLUGINS(Twin<0>, Twin<1>)
