#pragma once
// The words a Slurm submission is made of, as plain text functions (no GL, no Slurm): unit-tested
// in test_batch, used by `strata batch --slurm`.
#include <string>
#include <vector>

namespace strata::batch {

// "0-2", "1,4-6": Slurm's --array syntax for sorted indices.
std::string arraySpec(const std::vector<int>& indices);

// Shell-like words: blanks separate, '…' and "…" quote, \ escapes. "" or what is wrong.
std::string splitWords(const std::string& text, std::vector<std::string>& words);

}  // namespace strata::batch
