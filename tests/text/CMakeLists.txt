comand_add_test(NAME comand_text_tests LABEL text
  SRCS
    captions_test.cc
    json_stream_test.cc
    pos_test.cc
    word_vectors_test.cc
  DEPS comand_text)
# The word-vector tests run the converter binary (BinaryDir()/tools).
add_dependencies(comand_text_tests comand_convert_word_vectors)
