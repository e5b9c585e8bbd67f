'use strict';
// node-canopen calls node-crc's crc() once, for SDO block transfers:
//   crc(16, false, 0x1021, 0, 0, 0, 0, 0, data).readUInt16BE()
// i.e. CRC-16/XMODEM (poly 0x1021, init 0, no reflection, no final xor), returned as a
// big-endian Buffer. Any other parameters are refused rather than computed wrongly.
function crc(width, reflected, poly, init, xorOut, a, b, c, data) {
    if (width !== 16 || reflected || poly !== 0x1021 || init !== 0 || xorOut !== 0 || a || b || c)
        throw new Error('node-crc (antsm): only CRC-16/XMODEM is implemented');
    let r = 0;
    for (const byte of data) {
        r ^= byte << 8;
        for (let k = 0; k < 8; ++k)
            r = (r & 0x8000) ? ((r << 1) ^ 0x1021) & 0xFFFF : (r << 1) & 0xFFFF;
    }
    const out = Buffer.alloc(2);
    out.writeUInt16BE(r);
    return out;
}
module.exports = { crc };
