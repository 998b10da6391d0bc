// visform-permissions: the DDS Security documents of a swarm as XML on stdout,
// for deploy/swarm keys to sign (docs/security.md). The permissions come from
// dds::accessGrant, the rule the isolation audit applies.
//
//   visform-permissions governance --protection sign|encrypt
//   visform-permissions permissions --name robot2/vision --subject "CN=robot2/vision,O=visform"
//                       --not-before 2026-12-23T00:00:00 --not-after 2027-12-23T00:00:00
#include <iostream>
#include <string>

#include "visform/cli/program.hpp"
#include "visform/dds/permissions.hpp"

int main(int argc, char** argv) {
  visform::cli::Program program("visform-permissions",
                                "visform-permissions: DDS Security governance and permissions XML (docs/security.md)");
  CLI::App& app = program.app();
  app.require_subcommand(1);
  std::string protection = "sign", name, subject, notBefore, notAfter;
  auto* gov = app.add_subcommand("governance", "the domain's governance document");
  gov->add_option("--protection", protection, "sign: discovery, liveliness and RTPS messages signed; "
                                              "encrypt: also discovery and sample data encrypted");
  auto* perm = app.add_subcommand("permissions", "one participant's permissions document, from its access grant");
  perm->add_option("--name", name, "participant name: robot<k>/<service>, world or audit")->required();
  perm->add_option("--subject", subject, "certificate subject, RFC 2253 (CN=...,O=...)")->required();
  perm->add_option("--not-before", notBefore, "validity start, YYYY-MM-DDThh:mm:ss UTC")->required();
  perm->add_option("--not-after", notAfter, "validity end, YYYY-MM-DDThh:mm:ss UTC")->required();
  return program.run(argc, argv, [&] {
    namespace dds = visform::dds;
    if (gov->parsed())
      std::cout << dds::governanceXml(dds::protectionFromString(protection, "--protection"));
    else
      std::cout << dds::permissionsXml(name, subject, {notBefore, notAfter});
    return visform::cli::kExitOk;
  });
}
