// libFuzzer target: the knowledge-base loader. Any byte string must either parse or throw
// KnowledgeBaseError (never crash, hang or throw anything else); whatever parses must
// format and parse back to an equal knowledge base.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "nnc/errors.hpp"
#include "nnc/kb_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const rac::nnc::KnowledgeBase kb = rac::nnc::parse_knowledge_base(text, "fuzz.csv", 4096);
    const std::string again = rac::nnc::format_knowledge_base(kb, "round trip");
    if (!(rac::nnc::parse_knowledge_base(again, "again.csv", 4096) == kb)) std::abort();
  } catch (const rac::nnc::KnowledgeBaseError&) {
  }
  return 0;
}
