// The CiA 306 electronic data sheet (EDS) and the README's Markdown table of a device, both
// written from the device's one table of objects (protocol::OdRow rows, headers included).
// The text depends on nothing but its inputs (no clock, no locale), so a committed EDS can
// be compared byte for byte with what the table generates (`antsm eds`, tests/canopen).
#pragma once

#include "firmware/protocol/od_entry.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace antsm::sil {

struct EdsDevice {
  std::string file_name;  // FileInfo FileName
  std::string description;
  std::string created;  // the date the table last changed, mm-dd-yyyy (CiA 306)
  std::string vendor_name;
  std::uint32_t vendor_number = 0;
  std::string product_name;
  std::uint32_t product_number = 0;
  std::uint32_t revision_number = 0;
  std::uint8_t table_node_id = 1;  // the node-ID the rows were built with ($NODEID)
  unsigned rx_pdos = 0;
  unsigned tx_pdos = 0;
  std::vector<std::string> comments;  // [Comments], one line each
};

std::string eds_text(const EdsDevice& device, std::span<const protocol::OdRow> rows);

// | Index | Sub | Name | Type | Access | Range | Default | PDO |, one line per entry.
std::string od_markdown_table(const EdsDevice& device, std::span<const protocol::OdRow> rows);

// The devices `antsm eds` knows: "joint-board", "arm-controller".
std::vector<std::string> eds_device_names();
// The EDS or Markdown of a named device; throws std::invalid_argument naming the device.
std::string device_eds(const std::string& name);
std::string device_markdown(const std::string& name);

}  // namespace antsm::sil
