set terminal pngcairo size 1000,650 font ',10'
set output 'bench/results/speed_vs_error.png'
set datafile separator ','
set logscale x
set xlabel 'render + readback + PNG L1 encode, median ms (log)'
set ylabel 'RMSE against the 8x8 supersampled ground truth (1/255)'
set title 'glserve: speed against error (AMD EPYC, 2 cores; llvmpipe (LLVM 15.0.6, 256 bits); OpenGL )'
set key outside right
set grid
plot 'bench/results/speed_vs_error.csv' skip 1 using 18:($4 == 256 && strcol(1) eq "phong" ? $16 : 1/0) with points pt 7 ps 1.2 lc 1 title 'Phong 256', '' skip 1 using 18:($4 == 256 && strcol(1) eq "gouraud" ? $16 : 1/0) with points pt 5 ps 1.2 lc 1 title 'Gouraud 256', \
     'bench/results/speed_vs_error.csv' skip 1 using 18:($4 == 512 && strcol(1) eq "phong" ? $16 : 1/0) with points pt 7 ps 1.2 lc 2 title 'Phong 512', '' skip 1 using 18:($4 == 512 && strcol(1) eq "gouraud" ? $16 : 1/0) with points pt 5 ps 1.2 lc 2 title 'Gouraud 512', \
     'bench/results/speed_vs_error.csv' skip 1 using 18:($4 == 1024 && strcol(1) eq "phong" ? $16 : 1/0) with points pt 7 ps 1.2 lc 3 title 'Phong 1024', '' skip 1 using 18:($4 == 1024 && strcol(1) eq "gouraud" ? $16 : 1/0) with points pt 5 ps 1.2 lc 3 title 'Gouraud 1024', \
     '' skip 1 using 18:($19 == 1 ? $16 : 1/0) with points pt 6 ps 2.6 lw 2 lc rgb 'black' title 'fastest for its error (per size)', \
     'bench/results/speed_vs_error_models.csv' skip 1 using 14:(strcol(1) eq "bunny" && strcol(3) eq "phong" ? $13 : 1/0) with points pt 9 ps 1.4 lc 4 title 'bunny (Phong, 512, against a 4x4 truth, no encode)', \
     'bench/results/speed_vs_error_models.csv' skip 1 using 14:(strcol(1) eq "BoxTextured" && strcol(3) eq "phong" ? $13 : 1/0) with points pt 11 ps 1.4 lc 5 title 'BoxTextured (Phong, 512, against a 4x4 truth, no encode)'
