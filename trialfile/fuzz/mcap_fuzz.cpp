// libFuzzer entry: any bytes as an MCAP file, read strictly and tolerantly, every embedded
// omgidl schema parsed and every message decoded with it. Errors are fine; crashes, hangs,
// leaks and undefined behaviour are not.
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "talus/mcap/cdr.hpp"
#include "talus/mcap/idl.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/mcap/table.hpp"

using namespace talus::mcap;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (bool tolerant : {false, true}) {
    try {
      ReadOptions o;
      o.allow_truncated = tolerant;
      o.skip_bad_chunks = tolerant;
      McapReader r(std::vector<uint8_t>(data, data + size), "fuzz", o);
      std::map<uint16_t, std::unique_ptr<idl::Schema>> schemas;
      auto c = r.messages();
      MessageView m;
      int n = 0;
      while (c.next(m) && n++ < 5000) {
        if (!m.schema || m.schema->encoding != "omgidl") continue;
        try {
          auto& s = schemas[m.schema->id];
          if (!s) s = std::make_unique<idl::Schema>(idl::Schema::parse(m.schema->data, "fuzz"));
          const auto& root = s->root(m.schema->name);
          const auto j = cdr::decode(root, m.data, m.size);
          TableLayout t(root);
          t.observe(j);
          std::vector<std::string> cells;
          t.row(j, cells);
        } catch (const std::exception&) {
        }
      }
      (void)r.metadata();
      if (!tolerant) (void)validate(r);
    } catch (const std::exception&) {
    }
  }
  // The IDL parser on its own: the input as schema text.
  try {
    const auto s = idl::Schema::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    for (const auto& [name, t] : s.named()) {
      if (t->kind == idl::Kind::Struct && t->defined) {
        TableLayout tl(*t);
        (void)tl.columns();
      }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
