// The checks each mesh format gets before OpenMesh reads the file: OpenMesh's readers trust their
// input (a count they misread loops, an index they cannot read is used anyway, a colour out of
// range is undefined behaviour), so every file is checked first the way they will read it. Internal
// to the baker (mesh_loader.cpp); every problem is one InputError naming the file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace boxcast {

// The file's extension, lower case (".obj").
std::string lowerExtension(const std::filesystem::path& path);

// ---- OBJ (obj_check.cpp)

// Element counts so far: OBJ indices count from 1, and a negative one counts back from the latest
// element of its kind.
struct ObjCounts {
  long long positions = 0, texcoords = 0, normals = 0;
};

// Checks every line OpenMesh's OBJ reader acts on; returns the element counts for the cross-check
// after the read.
ObjCounts checkObjLines(const std::filesystem::path& path);

// ---- OFF (off_check.cpp): the header, then every element line (ASCII) or value (binary).
void checkOff(const std::filesystem::path& path);

// ---- PLY (ply_check.cpp): the header, then the data walked value by value up to the faces.
void checkPly(const std::filesystem::path& path);

// ---- STL (stl_check.cpp): a binary STL's triangle count against its size, and its coordinates.
void checkStl(const std::filesystem::path& path);

// ---- Declared counts (format_checks.cpp)

// Element counts a file's header declares (PLY "element NAME N", OFF's "V F E" line), and for
// ASCII files the data lines that follow (one element per line). OpenMesh's OFF reader keeps
// "reading" faces past the end of a truncated file, so the lines are counted here. -1: unknown
// (no header, binary data, or unreadable).
struct DeclaredCounts {
  long long vertices = -1, faces = -1;
  long long elements = -1;    // all elements the header declares
  long long data_lines = -1;  // non-empty lines after the header (ASCII only)
};

DeclaredCounts declaredCounts(const std::filesystem::path& path);

// A header that claims more elements than the file has lines for (ASCII) is named as such.
void checkDeclaredLines(const std::filesystem::path& path, const DeclaredCounts& declared);

// Everything checked before OpenMesh reads the file, by its extension. Returns an OBJ's element
// counts, for the cross-check after the read.
std::optional<ObjCounts> checkBeforeOpenMesh(const std::filesystem::path& path);

}  // namespace boxcast
