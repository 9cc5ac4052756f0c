pipe: {length_m: 85.0x, diameter_m: 0.0635}
detector: {reaches: 2}
