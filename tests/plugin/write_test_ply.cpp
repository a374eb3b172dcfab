// [plugin] test helper: any garment mesh the core reads -> the welded PLY MeshLab opens
// (per-wedge texcoords, mm), through the core's own reader and writer. Lets the
// meshlabserver tests feed MeshLab real data (the GarmentCode skirt OBJ, which
// MeshLab 2020.09 itself cannot import) and CLI fixtures.
//   write_test_ply <in.obj|in.ply> <unit of the input: mm|cm|m> <out.ply>
#include <iostream>

#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garment_writer.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: write_test_ply <in.obj|in.ply> <mm|cm|m> <out.ply>\n";
    return 2;
  }
  trueseams::io::GarmentReadOptions options;
  options.unit = trueseams::parseUnit(argv[2]);
  if (!options.unit) {
    std::cerr << "write_test_ply: unknown unit '" << argv[2] << "'\n";
    return 2;
  }
  const trueseams::io::GarmentReadResult read = trueseams::io::readGarment(argv[1], options);
  if (!read.status.ok()) {
    std::cerr << "write_test_ply: " << read.status.message << "\n";
    return static_cast<int>(read.status.code);
  }
  const trueseams::Status written = trueseams::io::writeGarmentPly(read.garment, argv[3]);
  if (!written.ok()) {
    std::cerr << "write_test_ply: " << written.message << "\n";
    return static_cast<int>(written.code);
  }
  return 0;
}
