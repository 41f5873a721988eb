// SHA-256 against the test vectors of FIPS 180-4's examples (NIST CSRC "SHA256.pdf",
// "SHA2_Additional.pdf") and the padding boundaries, where a message of 55, 56, 63 or 64 bytes
// needs one or two final blocks.
#include "core/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace heliadapt {
namespace {

TEST(Sha256, StandardVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Lengths around the 56-byte boundary of the padding (digests from coreutils' sha256sum).
TEST(Sha256, PaddingBoundaries) {
  EXPECT_EQ(Sha256Hex(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(Sha256Hex(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(Sha256Hex(std::string(63, 'a')), "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34");
  EXPECT_EQ(Sha256Hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

// Bytes above 0x7f (char is signed here) and a NUL inside the message are hashed as bytes.
TEST(Sha256, BinaryBytes) {
  const std::string bytes("\xff\x00\x80\x7f", 4);
  EXPECT_EQ(Sha256Hex(bytes), "050bda099af4c2a02b924a4439835d7a6cf66294499f1057a9dc9163ab92bd42");
}

}  // namespace
}  // namespace heliadapt
