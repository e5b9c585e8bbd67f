#!/usr/bin/env node
// A third-party CANopen master, node-canopen (npm `canopen`), against the project's devices:
// the firmware objects themselves, run by antsm-canopen-bridge behind ID#DATA lines. The
// master is configured from our EDS only (its $NODEID defaults resolved, as a configuration
// tool makes a DCF of it): it reads every object the EDS lists and compares it with its
// default, writes every writable object with a valid value and with an invalid one
// (expecting the right abort code), and checks that nothing refused changed. For a joint
// board it then runs the NMT services, walks CiA 402 to operation enabled through
// 0x6040/0x6041 in its own PDOs, sends torque commands, reads the feedback, and sees the
// watchdog's EMCY and the EMCY error reset; for an arm controller (the NMT master of its
// own bus, which takes no NMT commands) it checks the CiA 302 boot of its three boards (on
// the same bus) and its heartbeat and SYNC production against 0x1017 and 0x1006. Prints
// what it checked; exits 1 with the list of mismatches if any.
//
// With --can IFACE the devices are processes on a SocketCAN interface (the vcan tier): --bridge
// is then antsm-vcan-canopen, run once as the master's line relay (--relay) and once per
// device process (the joint board; or the arm controller and, as a process of their own,
// its three boards), each with its own sockets.
//
// Usage: conformance.js --bridge PATH --eds PATH [--device joint-board|arm-controller] [--node ID]
//                       [--can IFACE]
'use strict';

const { spawn } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { Device, Eds, DataType, SdoError, typeToRaw } = require('canopen');

function arg(name, fallback) {
    const k = process.argv.indexOf(name);
    if (k < 0 || k + 1 >= process.argv.length) {
        if (fallback === undefined)
            throw new Error(`missing ${name} (usage: --bridge PATH --eds PATH [--node ID])`);
        return fallback;
    }
    return process.argv[k + 1];
}

const bridgePath = arg('--bridge');
const edsPath = arg('--eds');
const kind = arg('--device', 'joint-board');
const can = arg('--can', '');
if (kind !== 'joint-board' && kind !== 'arm-controller')
    throw new Error(`--device ${kind}: expected joint-board or arm-controller`);
const node = parseInt(arg('--node', kind === 'joint-board' ? '0x11' : '0x01'));
// The boards' default RPDO COB-ID 0x201 is 0x200 + the arm controller's node-ID 1; facing an
// arm controller, the test's master takes another ID.
const masterId = kind === 'joint-board' ? 0x01 : 0x7F;

const failures = [];
function check(ok, what) {
    if (!ok)
        failures.push(what);
    return ok;
}
const hex = (v, n = 8) => '0x' + (v >>> 0).toString(16).toUpperCase().padStart(n, '0');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The EDS as a DCF for `node`: $NODEID+x defaults resolved (node-canopen reads them as 0).
function resolvedEds(file, id) {
    const text = fs.readFileSync(file, 'utf-8').replace(
        /^(DefaultValue=)\$NODEID\+(0x[0-9A-Fa-f]+|[0-9]+)\s*$/gm,
        (_, key, base) => key + '0x' + (parseInt(base) + id).toString(16).toUpperCase());
    const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'antsm-dcf-')), 'node.dcf');
    fs.writeFileSync(out, text);
    return out;
}

// The bridge process, its frames to the master and a record of everything the boards sent.
class Bridge {
    constructor(exe, device) {
        this.frames = [];
        this.listeners = [];
        this.devices = [];
        this.exe = exe;
        const args = can ? ['--relay', '--interface', can] : ['--device', kind, '--node', String(node)];
        this.proc = spawn(exe, args, { stdio: ['pipe', 'pipe', 'inherit'] });
        this.proc.on('exit', (code, sig) => {
            if (!this.closing)
                failures.push(`the bridge exited (${code ?? sig})`);
        });
        let pending = '';
        this.proc.stdout.on('data', (chunk) => {
            pending += chunk.toString();
            let nl;
            while ((nl = pending.indexOf('\n')) >= 0) {
                const line = pending.slice(0, nl);
                pending = pending.slice(nl + 1);
                const [id, data] = line.split('#');
                const m = { id: parseInt(id, 16), data: Buffer.from(data || '', 'hex') };
                this.frames.push(m);
                for (const l of this.listeners)
                    l(m);
                device.receive(m);
            }
        });
        device.addListener('message', (m) => {
            this.proc.stdin.write(
                m.id.toString(16).padStart(3, '0') + '#' + Buffer.from(m.data).toString('hex') + '\n');
        });
    }
    // --can: a device process on the bus (its own sockets), ended by close().
    spawnDevice(args) {
        const p = spawn(this.exe, [...args, '--interface', can], { stdio: ['ignore', 'inherit', 'inherit'] });
        p.on('exit', (code, sig) => {
            if (!this.closing)
                failures.push(`device process ${args.join(' ')} exited (${code ?? sig})`);
        });
        this.devices.push(p);
    }
    // The next frame with this COB-ID (and matching `pred`), within `ms`.
    next(id, ms = 500, pred = () => true) {
        return new Promise((resolve) => {
            const l = (m) => {
                if (m.id === id && pred(m)) {
                    clearTimeout(t);
                    this.listeners = this.listeners.filter((x) => x !== l);
                    resolve(m);
                }
            };
            const t = setTimeout(() => {
                this.listeners = this.listeners.filter((x) => x !== l);
                resolve(null);
            }, ms);
            this.listeners.push(l);
        });
    }
    close() {
        this.closing = true;
        this.proc.stdin.end();
        for (const p of this.devices)
            p.kill('SIGTERM');
    }
}

// Every VAR of the EDS: {key, index, subIndex, obj}.
function entries(eds) {
    const out = [];
    for (const obj of eds.values()) {
        if (obj.subNumber !== undefined && obj.subNumber > 0) {
            for (let s = 0; s < 256; ++s) {
                const sub = obj.at(s);
                if (sub)
                    out.push({ key: `${hex(obj.index, 4)}:${s}`, index: obj.index, subIndex: s, obj: sub });
            }
        }
        else {
            out.push({ key: `${hex(obj.index, 4)}:0`, index: obj.index, subIndex: 0, obj });
        }
    }
    return out;
}

const typeBytes = {
    [DataType.INTEGER8]: 1, [DataType.UNSIGNED8]: 1, [DataType.INTEGER16]: 2,
    [DataType.UNSIGNED16]: 2, [DataType.INTEGER32]: 4, [DataType.UNSIGNED32]: 4,
};
const typeRange = {
    [DataType.INTEGER8]: [-128, 127], [DataType.UNSIGNED8]: [0, 255],
    [DataType.INTEGER16]: [-32768, 32767], [DataType.UNSIGNED16]: [0, 65535],
    [DataType.INTEGER32]: [-2147483648, 2147483647], [DataType.UNSIGNED32]: [0, 4294967295],
};

async function sdoCode(promise) {
    try {
        await promise;
        return 0;
    }
    catch (e) {
        if (e instanceof SdoError)
            return e.code;
        throw e;
    }
}

// The board's rules between objects (firmware/node/joint_board_access.hpp) that this
// suite expects: a PDO's mapping (and the command slot 0x2124) is not written while the PDO
// is valid (0x06010000); the
// error history's entries beyond 0x1003:0 have no data (0x08000024), and 0x1003:0 takes
// only 0 (any other value 0x06090030).
function writeRule(e) {
    // 0x2124 (the command slot) rewrites the RPDO mapping: the same rule.
    return e.index === 0x1600 || e.index === 0x1A00 || (kind === 'joint-board' && e.index === 0x2124)
        ? 0x06010000 : 0;
}
function readRule(e, errors) {
    return e.index === 0x1003 && e.subIndex > errors ? 0x08000024 : 0;
}
function invalidValueRule(e) {
    return e.index === 0x1003 && e.subIndex === 0 ? 0x06090030 : 0;
}
// The EDS default as a number (DefaultValue, $NODEID already resolved).
const defaultOf = (o) => Number(o.defaultValue);

async function readEverything(device, list) {
    let compared = 0;
    let processData = 0;
    let noData = 0;
    for (const e of list) {
        const o = e.obj;
        const want = readRule(e, 0);  // the history is empty at boot
        const value = await device.sdo.upload({
            serverId: node, index: e.index, subIndex: e.subIndex, dataType: o.dataType,
        }).catch((err) => err);
        if (want !== 0) {
            check(value instanceof SdoError && value.code === want,
                `read ${e.key} (${o.parameterName}): ${value}, expected abort ${hex(want)}`);
            ++noData;
            continue;
        }
        if (!check(!(value instanceof Error), `read ${e.key} (${o.parameterName}): ${value}`))
            continue;
        if (o.pdoMapping === '1' || o.pdoMapping === true) {
            ++processData;  // process data: its value is the drive's, not a default
            continue;
        }
        const isText = o.dataType === DataType.VISIBLE_STRING;
        const expected = isText ? o.defaultValue : defaultOf(o);
        const got = isText ? value : Number(value);
        check(got === expected, `read ${e.key} (${o.parameterName}): ${got}, the EDS default ${expected}`);
        ++compared;
    }
    return { read: list.length, compared, processData, noData };
}

async function writeEverything(device, list) {
    const r = { accepted: 0, aborted: 0, readOnly: 0 };
    for (const e of list) {
        const o = e.obj;
        const bytes = typeBytes[o.dataType];
        const download = (data) => sdoCode(device.sdo.download({
            serverId: node, index: e.index, subIndex: e.subIndex, data, dataType: o.dataType,
        }));
        if (o.accessType === 'ro' || o.accessType === 'const') {
            const code = await download(Buffer.alloc(bytes || 1));
            check(code === 0x06010002, `write ${e.key} (read-only): abort ${hex(code)}, expected 0x06010002`);
            ++r.readOnly;
            continue;
        }
        // The default back: accepted, unless a rule between objects refuses it.
        const raw = typeToRaw(defaultOf(o), o.dataType);
        const rule = writeRule(e);
        const code = await download(raw);
        if (check(code === rule, `write ${e.key} = its default: abort ${hex(code)}, expected ${hex(rule)}`))
            rule === 0 ? ++r.accepted : ++r.aborted;
        // An invalid value: beyond the limits (0x06090031/32), else one byte too many.
        const [tmin, tmax] = typeRange[o.dataType];
        const low = o.lowLimit !== undefined ? o.lowLimit : tmin;
        const high = o.highLimit !== undefined ? o.highLimit : tmax;
        let bad;
        let want;
        if (invalidValueRule(e) !== 0) {
            bad = high;
            want = invalidValueRule(e);
        }
        else if (high < tmax) {
            bad = high + 1;
            want = 0x06090031;
        }
        else if (low > tmin) {
            bad = low - 1;
            want = 0x06090032;
        }
        if (bad !== undefined && rule === 0) {
            const c = await sdoCode(device.sdo.download({
                serverId: node, index: e.index, subIndex: e.subIndex, data: bad, dataType: o.dataType,
            }));
            check(c === want, `write ${e.key} = ${bad}: abort ${hex(c)}, expected ${hex(want)}`);
        }
        else {
            const c = await download(Buffer.alloc(bytes + 1));
            check(c === 0x06070012, `write ${e.key} with ${bytes + 1} bytes: abort ${hex(c)}, expected 0x06070012`);
        }
        ++r.aborted;
        // Nothing refused changed the object.
        const after = await device.sdo.upload({
            serverId: node, index: e.index, subIndex: e.subIndex, dataType: o.dataType,
        });
        check(Number(after) === defaultOf(o), `${e.key} after the writes: ${after}, expected ${defaultOf(o)}`);
    }
    return r;
}

async function nmtServices(device, bridge) {
    const hb = 0x700 + node;
    const states = [];
    const expect = async (what, send, state, ms = 400) => {
        const wait = bridge.next(hb, ms, (m) => m.data[0] === state);
        send();
        const m = await wait;
        check(m !== null, `NMT ${what}: no heartbeat with state ${hex(state, 2)}`);
        states.push(what);
    };
    await expect('start', () => device.nmt.startNode(node), 0x05);
    await expect('stop', () => device.nmt.stopNode(node), 0x04);
    await expect('enter pre-operational', () => device.nmt.enterPreOperational(node), 0x7F);
    await expect('reset node (boot-up)', () => device.nmt.resetNode(node), 0x00);
    await expect('reset communication (boot-up)', () => device.nmt.resetCommunication(node), 0x00);
    return states;
}

// CiA 402 through the master's own PDOs: its TPDO 0x201 is the boards' command PDO
// (3 INT16 torques, the controlword), its RPDO the board's feedback TPDO.
async function cia402(device, bridge) {
    const slots = [0x2100, 0x2101, 0x2102].map((i) => device.eds.addEntry(i, {
        parameterName: `Torque slot ${i - 0x2100}`, dataType: DataType.INTEGER16,
    }));
    const cw = device.eds.addEntry(0x2103, { parameterName: 'Controlword', dataType: DataType.UNSIGNED16 });
    device.eds.addTransmitPdo({ cobId: 0x200 + masterId, transmissionType: 254, dataObjects: [...slots, cw] });
    const feedback = { status: 0, position: 0, velocity: 0, count: 0 };
    device.pdo.on('pdo', ({ cobId, dataObjects }) => {
        if (cobId !== 0x180 + node)
            return;
        feedback.position = dataObjects[0].value;
        feedback.velocity = dataObjects[1].value;
        feedback.status = dataObjects[2].value;
        ++feedback.count;
    });
    // A 10 ms cycle (0x1006) with a 100 ms command watchdog (the event timer 0x1400:5, which
    // sets 0x2120): a script's timers are not a 1 kHz real-time loop.
    const cycleMs = 10;
    // The deadline first: a cycle the present one (4 ms) cannot hold would be refused.
    for (const [index, subIndex, data, dataType] of [[0x1400, 5, 100, DataType.UNSIGNED16],
        [0x1006, 0, cycleMs * 1000, DataType.UNSIGNED32]]) {
        const c = await sdoCode(device.sdo.download({ serverId: node, index, subIndex, data, dataType }));
        check(c === 0, `write ${hex(index, 4)}:${subIndex} = ${data}: abort ${hex(c)}`);
    }
    const periods = await device.sdo.upload({ serverId: node, index: 0x2120, dataType: DataType.UNSIGNED8 });
    check(periods === 9, `0x2120 after the event timer 100 ms at 10 ms: ${periods}, expected 9`);
    device.nmt.startNode();  // the master itself: its PDOs run in operational
    device.nmt.startNode(node);
    await sleep(50);
    const period = async (torque, controlword, n = 1) => {
        for (let k = 0; k < n; ++k) {
            slots[0].value = torque;
            cw.value = controlword;
            device.pdo.write(0x200 + masterId);
            device.sync.write();
            await sleep(cycleMs);
        }
    };
    const walked = [];
    for (const [name, word, status] of [['shutdown', 0x06, 0x21], ['switch on', 0x07, 0x23],
        ['enable operation', 0x0F, 0x27]]) {
        await period(0, word, 5);
        check((feedback.status & 0x6F) === status,
            `CiA 402 ${name}: statusword ${hex(feedback.status, 4)}, expected ${hex(status, 4)} under 0x006F`);
        walked.push(`${name} -> ${hex(status, 4)}`);
    }
    const sdoStatus = await device.sdo.upload({ serverId: node, index: 0x6041, dataType: DataType.UNSIGNED16 });
    check((sdoStatus & 0x6F) === 0x27, `0x6041 by SDO: ${hex(sdoStatus, 4)}, expected operation enabled`);
    const start = feedback.position;
    await period(200, 0x0F, 20);  // 20 % of 0.3 N m for about 0.2 s
    const torque = await device.sdo.upload({ serverId: node, index: 0x6077, dataType: DataType.INTEGER16 });
    check(torque === 200, `0x6077 under a 200 per mille command: ${torque}`);
    check(feedback.position - start > 100 && feedback.velocity > 0,
        `the joint under torque: moved ${feedback.position - start} increments, velocity ${feedback.velocity} mrad/s`);
    // Commands stop (SYNC goes on): the watchdog faults the drive with EMCY 0x8250.
    const emcy = bridge.next(0x80 + node, 1000, (m) => m.data.readUInt16LE(0) === 0x8250);
    for (let k = 0; k < 15; ++k) {
        device.sync.write();
        await sleep(cycleMs);
    }
    check((await emcy) !== null, 'no EMCY 0x8250 after the commands stopped');
    const reset = bridge.next(0x80 + node, 500, (m) => m.data.readUInt16LE(0) === 0x0000);
    await period(0, 0x80, 3);
    check((await reset) !== null, 'no EMCY 0x0000 after the fault reset');
    const errors = await device.sdo.upload({ serverId: node, index: 0x1003, subIndex: 1, dataType: DataType.UNSIGNED32 });
    check((errors & 0xFFFF) === 0x8250, `0x1003:1 after the watchdog: ${hex(errors)}`);
    return { walked, moved: feedback.position - start, feedbackPdos: feedback.count };
}

// The arm controller's own production: heartbeats every 0x1017 ms in operational, SYNC
// every 0x1006 us (counted over one second, within 10 %).
async function armProduction(device, bridge) {
    const hbMs = await device.sdo.upload({ serverId: node, index: 0x1017, dataType: DataType.UNSIGNED16 });
    const cycleUs = await device.sdo.upload({ serverId: node, index: 0x1006, dataType: DataType.UNSIGNED32 });
    const start = bridge.frames.length;
    await sleep(1000);
    const seen = bridge.frames.slice(start);
    const beats = seen.filter((m) => m.id === 0x700 + node);
    const syncs = seen.filter((m) => m.id === 0x80).length;
    check(beats.length >= 1000 / hbMs - 2 && beats.length <= 1000 / hbMs + 2,
        `${beats.length} heartbeats in 1 s, expected about ${1000 / hbMs}`);
    check(beats.every((m) => m.data[0] === 0x05), 'a heartbeat not in operational');
    const want = 1e6 / cycleUs;
    check(Math.abs(syncs - want) <= 0.1 * want, `${syncs} SYNCs in 1 s, expected about ${want}`);
    return { heartbeats: beats.length, syncs, hbMs, cycleUs };
}

// The arm controller boots its boards as a CiA 302 master (all on the bridge's one bus): each
// board's device type 0x1000 and product code 0x1018:02 are read, and its PDO mapping is
// written, before the board is sent NMT start; SYNC begins after the last start.
async function armBoot(bridge) {
    const boards = [0x11, 0x12, 0x13];
    for (let k = 0; k < 20 && !boards.every((b) => startIndex(bridge.frames, b) >= 0); ++k)
        await sleep(50);
    const answered = (b, index, sub, scs) => bridge.frames.findIndex((m) => m.id === 0x580 + b &&
        (m.data[0] & 0xE0) === scs && m.data.readUInt16LE(1) === index && m.data[3] === sub);
    let lastStart = -1;
    for (const b of boards) {
        const start = startIndex(bridge.frames, b);
        check(start >= 0, `board ${hex(b, 2)} was never started`);
        const type = answered(b, 0x1000, 0, 0x40);
        const product = answered(b, 0x1018, 2, 0x40);
        const mapping = answered(b, 0x1600, 0, 0x60);
        check(type >= 0 && type < start, `board ${hex(b, 2)}: 0x1000 not read before NMT start`);
        check(product >= 0 && product < start, `board ${hex(b, 2)}: 0x1018:02 not read before NMT start`);
        check(mapping >= 0 && mapping < start, `board ${hex(b, 2)}: 0x1600 not written before NMT start`);
        lastStart = Math.max(lastStart, start);
    }
    const firstSync = bridge.frames.findIndex((m) => m.id === 0x80);
    check(firstSync > lastStart, 'SYNC before every board was started');
    const sdo = bridge.frames.filter((m) => m.id >= 0x611 && m.id <= 0x613).length;
    return { boards: boards.length, sdoRequests: sdo };
}

function startIndex(frames, b) {
    return frames.findIndex((m) => m.id === 0x000 && m.data[0] === 0x01 && m.data[1] === b);
}

async function main() {
    // node-canopen's own parser reads the EDS (a malformed one throws).
    const eds = Eds.fromFile(edsPath);
    const dcf = Eds.fromFile(resolvedEds(edsPath, node));
    const master = new Device({ id: masterId });
    // The master produces SYNC (0x080), each one sent by the test's control period.
    master.eds.setSyncCobId(0x80);
    master.eds.setSyncGenerationEnable(true);
    master.mapRemoteNode({ id: node, eds: dcf, skipSdo: true, skipPdo: kind !== 'joint-board' });
    master.eds.addSdoClientParameter(node, 0x600 + node, 0x580 + node);
    const bridge = new Bridge(bridgePath, master);
    master.start();
    const booted = bridge.next(0x700 + node, can ? 10000 : 2000, (m) => m.data[0] === 0x00);
    if (can) {
        await sleep(300);  // the relay's socket is bound: every device frame reaches the master
        if (kind === 'joint-board') {
            bridge.spawnDevice(['--device', 'joint-board', '--node', String(node)]);
        } else {
            bridge.spawnDevice(['--device', 'joint-board', '--boards', '3', '--node', '17']);
            bridge.spawnDevice(['--device', 'arm-controller', '--boards', '0', '--node', String(node)]);
        }
    }
    const bootUp = await booted;
    check(bootUp !== null, 'no boot-up message');

    const list = entries(dcf);
    const reads = await readEverything(master, list);
    const writes = await writeEverything(master, list);
    const isBoard = kind === 'joint-board';
    const nmt = isBoard ? await nmtServices(master, bridge) : null;
    const drive = isBoard ? await cia402(master, bridge) : null;
    const boot = isBoard ? null : await armBoot(bridge);
    const arm = isBoard ? null : await armProduction(master, bridge);
    bridge.close();
    master.stop();

    console.log(`node-canopen ${require('canopen/package.json').version}, EDS ${path.basename(edsPath)} ` +
        `(${[...eds.values()].length} objects), node ${hex(node, 2)}` +
        (can ? `, device processes on ${can}` : ', antsm-canopen-bridge'));
    console.log(`  read ${reads.read} entries by SDO: ${reads.compared} equal their EDS default, ` +
        `${reads.processData} process data, ${reads.noData} empty error-history entries (0x08000024)`);
    console.log(`  writes: ${writes.accepted} accepted (the default back), ${writes.aborted} aborted ` +
        `with the expected code (out of range, too long, or a PDO rule), ${writes.readOnly} read-only refused`);
    if (nmt) {
        console.log(`  NMT: ${nmt.join(', ')}`);
        console.log(`  CiA 402 by PDO: ${drive.walked.join(', ')}; torque moved the joint ` +
            `${drive.moved} increments; ${drive.feedbackPdos} feedback PDOs; watchdog EMCY 0x8250 ` +
            'and error reset EMCY 0x0000 seen');
    }
    else {
        console.log(`  CiA 302 boot: ${boot.boards} boards identified (0x1000, 0x1018:02) and their ` +
            `PDOs written (${boot.sdoRequests} SDO requests) before NMT start; SYNC after the last start`);
        console.log(`  production: ${arm.heartbeats} heartbeats (0x1017 = ${arm.hbMs} ms, operational) ` +
            `and ${arm.syncs} SYNCs (0x1006 = ${arm.cycleUs} us) in 1 s`);
    }
    if (failures.length > 0) {
        console.log(`FAILED (${failures.length}):`);
        for (const f of failures)
            console.log('  ' + f);
        process.exit(1);
    }
    console.log('conformance: ok');
}

main().catch((e) => {
    console.error('conformance:', e);
    process.exit(1);
});
