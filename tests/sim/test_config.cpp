// The run configuration (sim/config/config.hpp): every bad value is refused with a message
// that names the key and the allowed range; --set overrides apply on top of the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>

#include "sim/config/config.hpp"

using namespace granular;

namespace {

// The ConfigError message of parsing `toml`, or "" when it is accepted.
std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_config(toml, "test.toml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_MESSAGE_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

}  // namespace

TEST(Config, DefaultsParseToTheDocumentedValues) {
  const RunConfig c = parse_config("", "defaults");
  EXPECT_EQ(c.system.N, 1000);
  EXPECT_DOUBLE_EQ(c.system.phi, 0.82);
  EXPECT_DOUBLE_EQ(c.system.inertia_factor, 0.125);
  EXPECT_DOUBLE_EQ(c.contact.kn, 1.0);
  EXPECT_DOUBLE_EQ(c.contact.kt, 0.2);
  EXPECT_DOUBLE_EQ(c.contact.eta_n, 1.0);
  EXPECT_DOUBLE_EQ(c.contact.eta_t, 1.0);
  EXPECT_EQ(c.contact.normal_force, NormalForce::clipped);
  EXPECT_DOUBLE_EQ(c.integrator.dt, 0.05);
  EXPECT_EQ(c.protocol.kind, "sllod");
  // The resolved TOML holds every key and parses back to the same configuration.
  const RunConfig again = parse_config(c.resolved_toml, "resolved");
  EXPECT_EQ(again.resolved_toml, c.resolved_toml);
  EXPECT_EQ(load_config("").resolved_toml, c.resolved_toml);
}

TEST(Config, ValuesFromTheFileAreRead) {
  const RunConfig c = parse_config("[system]\nN = 400\nphi = 0.84\n[contact]\nmu = 2.0\nnormal_force = \"unclipped\"\n",
                                   "t");
  EXPECT_EQ(c.system.N, 400);
  EXPECT_DOUBLE_EQ(c.system.phi, 0.84);
  EXPECT_DOUBLE_EQ(c.contact.mu, 2.0);
  EXPECT_EQ(c.contact.normal_force, NormalForce::unclipped);
}

TEST(Config, NegativeN) {
  const std::string m = error_of("[system]\nN = -4\n");
  EXPECT_MESSAGE_HAS(m, "system.N = -4");
  EXPECT_MESSAGE_HAS(m, "out of range");
  EXPECT_MESSAGE_HAS(m, "[4, 1e+08]");
  EXPECT_MESSAGE_HAS(m, "test.toml");
}

TEST(Config, NNotDivisibleByFour) {
  const std::string m = error_of("[system]\nN = 1001\n");
  EXPECT_MESSAGE_HAS(m, "system.N = 1001");
  EXPECT_MESSAGE_HAS(m, "divisible by 4");
  EXPECT_EQ(error_of("[system]\nN = 1004\n"), "");
}

TEST(Config, NMustBeAnInteger) {
  EXPECT_MESSAGE_HAS(error_of("[system]\nN = 100.5\n"), "system.N");
  EXPECT_MESSAGE_HAS(error_of("[system]\nN = 100.5\n"), "integer");
  EXPECT_MESSAGE_HAS(error_of("[system]\nN = \"many\"\n"), "system.N must be a number");
}

TEST(Config, PhiOutsideTheOpenInterval) {
  for (const char* bad : {"0", "0.0", "-0.1", "0.9069", "0.95", "1.0"}) {
    const std::string m = error_of(std::string("[system]\nphi = ") + bad + "\n");
    EXPECT_MESSAGE_HAS(m, "system.phi");
    EXPECT_MESSAGE_HAS(m, "(0, 0.9069)");
  }
  for (const char* good : {"0.0001", "0.84", "0.9"}) EXPECT_EQ(error_of(std::string("[system]\nphi = ") + good + "\n"), "");
}

TEST(Config, NegativeFriction) {
  const std::string m = error_of("[contact]\nmu = -0.1\n");
  EXPECT_MESSAGE_HAS(m, "contact.mu = -0.1");
  EXPECT_MESSAGE_HAS(m, "[0, 100]");
  EXPECT_EQ(error_of("[contact]\nmu = 0\n"), "");  // frictionless is allowed
}

TEST(Config, TimeStepTooLargeForTheContactStiffness) {
  // The collision time is pi with the defaults; dt = 0.7 > 0.2 pi.
  std::string m = error_of("[integrator]\ndt = 0.7\n");
  EXPECT_MESSAGE_HAS(m, "integrator.dt = 0.7");
  EXPECT_MESSAGE_HAS(m, "too large");
  // A stiffer contact shortens the collision: dt = 0.05 is too large for k_n = 100.
  m = error_of("[contact]\nkn = 100.0\n");
  EXPECT_MESSAGE_HAS(m, "integrator.dt = 0.05");
  EXPECT_MESSAGE_HAS(m, "too large");
  EXPECT_EQ(error_of("[contact]\nkn = 100.0\n[integrator]\ndt = 0.005\n"), "");
  EXPECT_MESSAGE_HAS(error_of("[integrator]\ndt = 0\n"), "integrator.dt");
  EXPECT_MESSAGE_HAS(error_of("[integrator]\ndt = -0.01\n"), "integrator.dt");
}

TEST(Config, UnknownKey) {
  const std::string m = error_of("[system]\nNN = 4\n");
  EXPECT_MESSAGE_HAS(m, "unknown key \"system.NN\"");
  EXPECT_MESSAGE_HAS(m, "granular config --defaults");
}

TEST(Config, UnknownSection) {
  const std::string m = error_of("[sytem]\nN = 4\n");
  EXPECT_MESSAGE_HAS(m, "unknown section [sytem]");
  EXPECT_MESSAGE_HAS(error_of("N = 4\n"), "N");  // a bare top-level key is no section either
}

TEST(Config, InitialFileNotFound) {
  const std::string m = error_of("[system]\ninitial = \"/nonexistent/start.h5\"\n");
  EXPECT_MESSAGE_HAS(m, "system.initial");
  EXPECT_MESSAGE_HAS(m, "/nonexistent/start.h5");
  EXPECT_MESSAGE_HAS(m, "not found");
}

TEST(Config, MalformedToml) {
  const std::string m = error_of("[system]\nN = 4\nphi = = 0.8\n");
  EXPECT_MESSAGE_HAS(m, "invalid TOML");
  EXPECT_MESSAGE_HAS(m, "line 3");
  EXPECT_MESSAGE_HAS(error_of("[system\nN = 4\n"), "invalid TOML");
}

TEST(Config, StringChoices) {
  const std::string m = error_of("[contact]\nnormal_force = \"soft\"\n");
  EXPECT_MESSAGE_HAS(m, "contact.normal_force");
  EXPECT_MESSAGE_HAS(m, "\"clipped\", \"unclipped\"");
  EXPECT_MESSAGE_HAS(error_of("[protocol]\nkind = 3\n"), "protocol.kind must be a string");
}

TEST(Config, SetOverridesApplyOnTopOfTheFile) {
  const std::string file = "[system]\nN = 400\n[contact]\nmu = 0.5\n";
  const RunConfig c = parse_config(file, "t", {"contact.mu=2.0", "system.phi = 0.8", "contact.normal_force=unclipped"});
  EXPECT_EQ(c.system.N, 400);          // kept from the file
  EXPECT_DOUBLE_EQ(c.contact.mu, 2.0);  // overridden
  EXPECT_DOUBLE_EQ(c.system.phi, 0.8);  // added, spaces trimmed
  EXPECT_EQ(c.contact.normal_force, NormalForce::unclipped);  // a bare word is a string
  // Overrides are validated like file values.
  std::string m = error_of(file, {"system.phi=0.95"});
  EXPECT_MESSAGE_HAS(m, "system.phi");
  EXPECT_MESSAGE_HAS(m, "(0, 0.9069)");
  EXPECT_MESSAGE_HAS(error_of(file, {"system.N=10"}), "divisible by 4");
  m = error_of(file, {"contact.friction=1"});
  EXPECT_MESSAGE_HAS(m, "unknown key \"contact.friction\"");
  EXPECT_MESSAGE_HAS(m, "--set");
  EXPECT_MESSAGE_HAS(error_of(file, {"contact.mu"}), "section.key=value");
}

// A bare --set word is stored as a TOML string; bytes a TOML string cannot hold would read
// back as another value, and the run could never resume (found by fuzz_config,
// tests/fuzz/corpus/config/config_override_not_utf8.bin). They are refused; UTF-8 text is not.
TEST(Config, SetValueThatIsNotUtf8TextIsRefused) {
  const std::string file = "[system]\nN = 400\n";
  for (const std::string& bad : {std::string("contact.normal_force=clip\xF9"), std::string("system.initial=a\x01b"),
                                std::string("system.initial=\xC0\xAF"), std::string("system.initial=\xED\xA0\x80")}) {
    const std::string m = error_of(file, {bad});
    EXPECT_MESSAGE_HAS(m, "not UTF-8 text");
  }
  const RunConfig c = parse_config(file, "t", {"output.file=d\xC3\xA9part.h5"});  // "départ.h5"
  EXPECT_EQ(c.output.file, "d\xC3\xA9part.h5");
  EXPECT_EQ(parse_config(c.resolved_toml, "resolved").output.file, c.output.file);
}

TEST(Config, LoadConfigReadsAFileAndRefusesAMissingOne) {
  const auto dir = std::filesystem::temp_directory_path() / ("granular_test_config_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "run.toml").string();
  {
    std::ofstream out(path);
    out << "[system]\nN = 40\n[contact]\nmu = 0.2\n";
  }
  const RunConfig c = load_config(path, {"contact.mu=0.3"});
  EXPECT_EQ(c.system.N, 40);
  EXPECT_DOUBLE_EQ(c.contact.mu, 0.3);
  {
    std::ofstream out(path);
    out << "[contact]\nmu = -1\n";
  }
  try {
    load_config(path);
    ADD_FAILURE() << "mu = -1 accepted";
  } catch (const ConfigError& e) {
    EXPECT_MESSAGE_HAS(std::string(e.what()), path);  // names the file
    EXPECT_MESSAGE_HAS(std::string(e.what()), "contact.mu");
  }
  std::filesystem::remove_all(dir);
  try {
    load_config(path);
    ADD_FAILURE() << "missing file accepted";
  } catch (const ConfigError& e) {
    EXPECT_MESSAGE_HAS(std::string(e.what()), "not found");
  }
}

TEST(Config, CollisionTimeIsTheDampedHalfPeriod) {
  ContactParams c;  // k_n = 1, eta_n = 1, reduced mass 1/2: omega = sqrt(2 - 1) = 1
  EXPECT_NEAR(collision_time(c, 1.0), 3.141592653589793, 1e-12);
  c.eta_n = 0.0;
  EXPECT_NEAR(collision_time(c, 1.0), 3.141592653589793 / std::sqrt(2.0), 1e-12);
}

TEST(Config, DefaultsDocumentEveryKey) {
  const std::string doc = defaults_toml();
  for (const auto& k : config_keys()) {
    EXPECT_NE(doc.find("\n" + k.key + " = "), std::string::npos) << k.dotted();
    EXPECT_NE(doc.find("[" + k.section + "]"), std::string::npos) << k.section;
  }
  // And the document is itself a valid configuration equal to the defaults.
  EXPECT_EQ(parse_config(doc, "defaults.toml").resolved_toml, parse_config("", "x").resolved_toml);
}
