// storage/src/world_file.cpp: a world configuration on its own, read by the experiment's "world" reader.
#include "storage/world_file.h"

#include <string>

#include "common/error.h"
#include "json_reader.h"
#include "storage/atomic_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace storage {

nlohmann::json toJson(const sim::WorldConfig& world) { return detail::worldJson(world); }

sim::WorldConfig worldFromJson(const nlohmann::json& json, const std::string& source)
{
    return worldFromJson(json, source, sim::WorldConfig{});
}

sim::WorldConfig worldFromJson(const nlohmann::json& json, const std::string& source, const sim::WorldConfig& base)
{
    sim::WorldConfig world =
        detail::readWorld(detail::fileReader(source, detail::Writer::User, detail::kWorldKind), json, "", base);
    try {
        world.validate();
    } catch (const common::Error& e) {
        common::rethrowWithContext(source, e);
    }
    return world;
}

sim::WorldConfig parseWorld(const std::string& text, const std::string& source)
{
    return worldFromJson(parseJsonText(text, source), source);
}

sim::WorldConfig loadWorld(const std::string& path) { return parseWorld(readUserFile(path, FileKind::World), path); }

}  // namespace storage
