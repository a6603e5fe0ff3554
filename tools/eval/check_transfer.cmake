# ctest: netsketch-eval recognition and sdr on subsets of the real data (each target left out of
# its database, one random other person's pair as the source). Fails unless the CSVs and the plot
# are written; on 20 London targets with source noise of variance 4 the proposed hierarchy
# identifies more targets than Blanz and than Blanz + ASM; at variance 16 its brow SDR on the London
# smiles is below Blanz's; and bad options are refused, naming the option.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
function(run_eval name)
  execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "netsketch-eval ${name} failed (${rc})")
  endif()
endfunction()
# Reads "expression,method,variance,sdr,rank1,mse" rows into <prefix>_<method>_<variance>.
function(read_scores csv column prefix)
  file(STRINGS ${csv} lines REGEX "^smiling,")
  foreach(line IN LISTS lines)
    string(REPLACE "," ";" f "${line}")
    list(GET f 1 method)
    list(GET f 2 variance)
    list(GET f ${column} value)
    set(${prefix}_${method}_${variance} ${value} PARENT_SCOPE)
  endforeach()
endfunction()

run_eval(recognition recognition --database ${DATA}/london --limit 20 --trials 2 --variances 0,4
         --methods proposed,blanz,blanz_asm --out ${OUT}/recognition.csv)
read_scores(${OUT}/recognition.csv 4 rank1)
message("rank-1 at variance 4: proposed ${rank1_proposed_4}, Blanz ${rank1_blanz_4}, Blanz + ASM ${rank1_blanz_asm_4}")
if(NOT rank1_proposed_4 GREATER rank1_blanz_4 OR NOT rank1_proposed_4 GREATER rank1_blanz_asm_4)
  message(FATAL_ERROR "the proposed method does not identify more targets than both baselines")
endif()

run_eval(sdr sdr --database ${DATA}/london --database ${DATA}/ict/ict_lm68.txt,identities=8,seed=2
         --limit 4 --trials 2 --variances 0,16 --methods proposed,blanz,blanz_asm,truth
         --out ${OUT}/sdr.csv --plot ${OUT}/sdr.svg)
foreach(f sdr.csv sdr.svg)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "${f} not written")
  endif()
endforeach()
file(STRINGS ${OUT}/sdr.csv labels REGEX "^(happiness|sadness|surprise|fear|anger|disgust),proposed,16,")
list(LENGTH labels label_count)
if(NOT label_count EQUAL 6)
  message(FATAL_ERROR "sdr.csv has ${label_count} of the six ICT expressions")
endif()
read_scores(${OUT}/sdr.csv 3 sdr)
message("smiling SDR at variance 16: proposed ${sdr_proposed_16}, Blanz ${sdr_blanz_16}")
if(NOT sdr_proposed_16 LESS sdr_blanz_16)
  message(FATAL_ERROR "the proposed method's brow SDR is not below Blanz's under noise")
endif()

# Bad inputs are refused before any work, naming the option (or the duplicated person).
function(expect_refusal pattern)
  execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "'${ARGN}' was not refused with '${pattern}' (rc ${rc}): ${err}")
  endif()
endfunction()
expect_refusal("--methods: expected .* got 'nonsense'" sdr --database ${DATA}/london --methods proposed,nonsense)
expect_refusal("--match-points: expected an integer in \\[2, 68\\], got '100'" sdr --database ${DATA}/london --match-points 100)
expect_refusal("--limit: expected an integer in \\[0, 1000000\\], got '-1'" recognition --database ${DATA}/london --limit -1)
expect_refusal("--expressions: 'smile' is not in the database" sdr --database ${DATA}/london --expressions smile)
expect_refusal("--plot: this command writes no plot" recognition --database ${DATA}/london --plot x.svg)
expect_refusal("--sketches: no directory" sdr --database ${DATA}/london --figure x.svg --sketches ${OUT}/none)
expect_refusal("'london/001' has several pairs" sdr --database ${DATA}/london --database ${DATA}/london --limit 2)
