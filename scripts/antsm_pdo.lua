-- Wireshark dissector for the process data of antsm's arm buses (firmware/protocol/joint_pdo.hpp):
--   feedback TPDO of each joint board, COB-ID 0x180 + node-ID (0x181-0x1FF), 8 bytes:
--     position actual 0x6064 (INT32, increments), velocity 0x2110 (INT16, mrad/s),
--     statusword 0x6041 (UINT16, with its CiA 402 state and in bits 14-15 the board's
--     feedback alive counter);
--   command RPDO shared by an arm's boards, COB-ID 0x200 + the arm controller's node-ID
--   (0x201-0x27F), 8 bytes: target torque 0x6071 of slots 0, 1, 2 (INT16, per mille of each
--   board's rated torque 0x6076), controlword 0x6040 (UINT16, with its command and in bits
--   12-15 the arm controller's alive counter; firmware/node/command_freshness.hpp).
-- Load it with `tshark -X lua_script:scripts/antsm_pdo.lua -r bus-F1.pcap` or copy it into
-- Wireshark's personal plugins folder. It takes these CAN-IDs from the "can.id" table, so
-- the other CANopen frames stay with Wireshark's own dissector (-d can.subdissector,canopen).
-- A frame of another length is marked malformed and not decoded.

local antsm = Proto("antsm", "antsm CANopen process data")
local band = bit.band  -- Wireshark's BitOp library (Lua 5.2 has no & operator)

local can_id = Field.new("can.id")

local f = antsm.fields
f.kind = ProtoField.string("antsm.kind", "PDO")
f.node = ProtoField.uint8("antsm.node", "Node-ID", base.HEX)
f.position = ProtoField.int32("antsm.position", "Position actual value 0x6064 (increments)")
f.velocity = ProtoField.int16("antsm.velocity", "Velocity actual 0x2110 (mrad/s)")
f.statusword = ProtoField.uint16("antsm.statusword", "Statusword 0x6041", base.HEX)
f.state = ProtoField.string("antsm.state", "CiA 402 state")
f.sw_ready = ProtoField.bool("antsm.statusword.ready", "Ready to switch on", 16, nil, 0x0001)
f.sw_on = ProtoField.bool("antsm.statusword.switched_on", "Switched on", 16, nil, 0x0002)
f.sw_enabled = ProtoField.bool("antsm.statusword.operation_enabled", "Operation enabled", 16, nil, 0x0004)
f.sw_fault = ProtoField.bool("antsm.statusword.fault", "Fault", 16, nil, 0x0008)
f.sw_voltage = ProtoField.bool("antsm.statusword.voltage_enabled", "Voltage enabled", 16, nil, 0x0010)
f.sw_quick = ProtoField.bool("antsm.statusword.quick_stop", "Quick stop (0: active)", 16, nil, 0x0020)
f.sw_disabled = ProtoField.bool("antsm.statusword.switch_on_disabled", "Switch on disabled", 16, nil, 0x0040)
f.sw_remote = ProtoField.bool("antsm.statusword.remote", "Remote", 16, nil, 0x0200)
f.sw_limit = ProtoField.bool("antsm.statusword.internal_limit", "Internal limit active (0x607D)", 16, nil, 0x0800)
f.sw_alive = ProtoField.uint16("antsm.statusword.alive", "Feedback alive counter", base.DEC, nil, 0xC000)
f.torque0 = ProtoField.int16("antsm.torque0", "Target torque 0x6071, slot 0 (per mille)")
f.torque1 = ProtoField.int16("antsm.torque1", "Target torque 0x6071, slot 1 (per mille)")
f.torque2 = ProtoField.int16("antsm.torque2", "Target torque 0x6071, slot 2 (per mille)")
f.controlword = ProtoField.uint16("antsm.controlword", "Controlword 0x6040", base.HEX)
f.command = ProtoField.string("antsm.command", "CiA 402 command")
f.cw_on = ProtoField.bool("antsm.controlword.switch_on", "Switch on", 16, nil, 0x0001)
f.cw_voltage = ProtoField.bool("antsm.controlword.enable_voltage", "Enable voltage", 16, nil, 0x0002)
f.cw_quick = ProtoField.bool("antsm.controlword.quick_stop", "Quick stop (0: active)", 16, nil, 0x0004)
f.cw_enable = ProtoField.bool("antsm.controlword.enable_operation", "Enable operation", 16, nil, 0x0008)
f.cw_reset = ProtoField.bool("antsm.controlword.fault_reset", "Fault reset", 16, nil, 0x0080)
f.cw_halt = ProtoField.bool("antsm.controlword.halt", "Halt", 16, nil, 0x0100)
f.cw_alive = ProtoField.uint16("antsm.controlword.alive", "Command alive counter", base.DEC, nil, 0xF000)

local malformed = ProtoExpert.new("antsm.malformed", "PDO of the wrong length",
                                  expert.group.MALFORMED, expert.severity.ERROR)
antsm.experts = { malformed }

-- CiA 402 Table 30: the state from the statusword.
local function state_of(sw)
  local low4 = band(sw, 0x4F)
  local low6 = band(sw, 0x6F)
  if low4 == 0x00 then return "Not ready to switch on" end
  if low4 == 0x40 then return "Switch on disabled" end
  if low6 == 0x21 then return "Ready to switch on" end
  if low6 == 0x23 then return "Switched on" end
  if low6 == 0x27 then return "Operation enabled" end
  if low6 == 0x07 then return "Quick stop active" end
  if low4 == 0x0F then return "Fault reaction active" end
  if low4 == 0x08 then return "Fault" end
  return "Unknown"
end

-- CiA 402 Table 29: the command of a controlword.
local function command_of(cw)
  if band(cw, 0x0080) ~= 0 then return "Fault reset" end
  if band(cw, 0x0002) == 0 then return "Disable voltage" end
  if band(cw, 0x0006) == 0x0002 then return "Quick stop" end
  if band(cw, 0x000F) == 0x0006 then return "Shutdown" end
  if band(cw, 0x000F) == 0x0007 then return "Switch on / disable operation" end
  if band(cw, 0x000F) == 0x000F then return "Enable operation" end
  return "Unknown"
end

local function feedback(tvb, pinfo, tree, node)
  local pos = tvb(0, 4):le_int()
  local vel = tvb(4, 2):le_int()
  local sw = tvb(6, 2):le_uint()
  local state = state_of(sw)
  tree:add(f.kind, "feedback TPDO")
  tree:add(f.node, node)
  tree:add_le(f.position, tvb(0, 4))
  tree:add_le(f.velocity, tvb(4, 2))
  local s = tree:add_le(f.statusword, tvb(6, 2))
  s:append_text(" (" .. state .. ")")
  s:add(f.state, tvb(6, 2), state)
  for _, flag in ipairs({ f.sw_ready, f.sw_on, f.sw_enabled, f.sw_fault, f.sw_voltage, f.sw_quick,
                         f.sw_disabled, f.sw_remote, f.sw_limit, f.sw_alive }) do
    s:add_le(flag, tvb(6, 2))
  end
  pinfo.cols.info = string.format("Feedback node 0x%02X: %d inc, %d mrad/s, %s", node, pos, vel, state)
end

local function command(tvb, pinfo, tree, node)
  local cw = tvb(6, 2):le_uint()
  local name = command_of(cw)
  tree:add(f.kind, "command RPDO")
  tree:add(f.node, node)
  tree:add_le(f.torque0, tvb(0, 2))
  tree:add_le(f.torque1, tvb(2, 2))
  tree:add_le(f.torque2, tvb(4, 2))
  local c = tree:add_le(f.controlword, tvb(6, 2))
  c:append_text(" (" .. name .. ")")
  c:add(f.command, tvb(6, 2), name)
  for _, flag in ipairs({ f.cw_on, f.cw_voltage, f.cw_quick, f.cw_enable, f.cw_reset, f.cw_halt,
                         f.cw_alive }) do
    c:add_le(flag, tvb(6, 2))
  end
  pinfo.cols.info = string.format("Command of node 0x%02X: %d, %d, %d per mille, %s", node,
                                  tvb(0, 2):le_int(), tvb(2, 2):le_int(), tvb(4, 2):le_int(), name)
end

function antsm.dissector(tvb, pinfo, root)
  pinfo.cols.protocol = "antsm"
  local id = can_id()
  local cob = id and id.value or 0
  local tree = root:add(antsm, tvb())
  if tvb:len() ~= 8 then
    tree:add_proto_expert_info(malformed, string.format("%d bytes, expected 8", tvb:len()))
    pinfo.cols.info = string.format("Malformed PDO 0x%03X: %d bytes, expected 8", cob, tvb:len())
    return tvb:len()
  end
  if cob >= 0x181 and cob <= 0x1FF then
    feedback(tvb, pinfo, tree, cob - 0x180)
  else
    command(tvb, pinfo, tree, cob - 0x200)
  end
  return tvb:len()
end

local ids = DissectorTable.get("can.id")
for cob = 0x181, 0x1FF do ids:add(cob, antsm) end
for cob = 0x201, 0x27F do ids:add(cob, antsm) end
