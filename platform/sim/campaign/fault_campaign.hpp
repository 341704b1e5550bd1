// campaign --variant faults: every fault kind injected in every phase it can occur in, and
// whether each run ends in the terminal safe state docs/safety.md gives for it, within its
// bound (the table of outcomes per fault and phase in docs/safety.md comes from here).
#pragma once

#include <cstdint>
#include <string>

namespace campaign {

struct FaultCampaignOptions {
  int runs = 324;  // spread over the kind x phase cells, several seeds each
  std::uint64_t seed = 1;
  std::string out = "build/campaign";
  std::string tables = "tables";
  int jobs = 2;
};

// Returns 0 when every run reached its documented terminal state within its bound, none was
// armed at the end and no unexpected motor cut happened above 0.3 m; 1 otherwise; 2 on a
// run that could not be built or flown.
int run_fault_campaign(const FaultCampaignOptions& o);

}  // namespace campaign
