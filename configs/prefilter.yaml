# dgpos IMU prefilter (thesis ch. 3-4; docs/signal.md section 8). Units in the key names.
# Used by `dgpos prefilter --config configs/prefilter.yaml` and by the pipeline, which
# overrides `prefilter.method` with each of:
#   none butterworth dither bartlett hann hamming blackman kaiser remez ls ls+denoise
prefilter:
  method: ls              # see above; "ls" = thesis eq. 3.8-3.9 least squares
  order: 120              # FIR order L (L + 1 taps), even; thesis Table 3.2 uses ~120 at 64 Hz
  cutoff_hz: 8.0          # pass-band edge / cut-off [Hz] (thesis: 8 Hz at 64 Hz)
  transition_hz: 2.0      # remez / ls: stop band from cutoff + transition [Hz]
  kaiser_beta: 5.0        # kaiser window shape
  weights: [100, 1]       # remez / ls: [pass, stop] weights (heavy pass band, as the thesis)
  butter_order: 9         # butterworth comparison filter order (thesis Table 3.2: 9, cut-off 8 Hz)
  phase: zero             # zero (forward-backward) | linear (tags shifted by L/2) | causal
  quantity: increments    # increments | rates (divide by each interval, filter, multiply back)
  gap_factor: 1.5         # an interval above 1.5 x nominal splits the record (never filtered across)
  spectrum_nperseg: 1024  # Welch segment of the report spectra
  dither:
    enabled: false        # RLG dither-spike removal before the low-pass (method "dither": only this)
    static_s: 0           # leading static span for the spike windows [s]; 0 = whole record
    mode: fft             # fft (thesis 3.1 spike clipping) | notch (adaptive notch at the strongest spike)
    notch_rho: 0.98       # notch pole radius (bandwidth ~ (1 - rho) fs / pi)
    notch_mu: 0.002       # notch adaptation gain (0 = fixed at the detected frequency)
    slice: 8192           # FFT slice [samples]
    k_sigma: 3.0          # spikes: amplitude above m + k sigma (m, sigma without the top 10 %)
    exclude_top: 0.10
    min_hz: 10.0          # never touch bins below this [Hz] (motion band)
  denoise:
    enabled: false        # wavelet de-noising after the low-pass (method "ls+denoise" turns it on)
    wavelet: db10         # dbN (PyWavelets) or orderT (thesis: T taps; order20 = db10)
    levels: 5             # DWT levels L (m = 1 coarsest .. L finest)
    threshold: sure       # sure | hybrid | universal
    hard: false           # hard instead of soft thresholding
    boundary: symmetric   # symmetric | periodization
    relowpass: true       # low-pass again after thresholding (removes its alias leakage above the cut-off)
  noise:                  # 1/f^gamma + white model (eq. 4.10), EM on high-passed raw data
    wavelet: db6
    highpass_hz: 2.0      # high-pass cut-off before estimation [Hz]
    min_band_hz: 2.0      # lowest wavelet band edge used [Hz]
    skip_finest: false    # leave out [fs/4, fs/2] (see docs/noise-monte-carlo.md)
    window: 4096          # moving windows for the report [samples]
    step: 1024
